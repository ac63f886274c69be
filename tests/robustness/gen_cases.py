# Writes tests/robustness/cases.txt (run: python3 tests/robustness/gen_cases.py; commit both).
lines = ["# Robustness corpus (tests/robustness/README.md): NAME | EXIT | NEEDLE | ARGS of `vasotone`.",
         "# @C@ = the generated corpus (vasotone_make_corpus), @S@ = the source tree. Every case is a ctest test.",
         "# Tables: every case through `tables info` (which verifies checksum, hash, shapes, indices and values);",
         "# a subset also through `tables query`, `run --fallback error` and `tables merge` (the field reader)."]
def case(name, code, needle, args):
    assert '|' not in needle and ';' not in args and ';' not in needle
    lines.append(f"{name} | {code} | {needle} | {args}")
def ds(d): return d.replace('/', '_')
nan_sets = ["/grid/no_ratio", "/grid/mean_pressure", "/mesh/nodes", "/points/sweep_pressure",
            "/points/sweep_area", "/points/fit", "/points/fit_rms", "/points/no_media_mean",
            "/points/ros_media_mean", "/points/lambda_a_media_mean", "/points/unloaded_area",
            "/points/no_ratio", "/points/mean_pressure", "/points/c_no", "/points/c_ros",
            "/points/lambda_a", "/points/lambda_s", "/transient/rates", "/transient/weights",
            "/transient/rms", "/transient/row_weights", "/surrogate/no_ratio", "/surrogate/coefficients",
            "/build/point_seconds", "/build/build_seconds"]
fields = {"/points/c_no", "/points/c_ros", "/points/lambda_a", "/points/lambda_s"}
case("table-good-info", 0, "(complete)", "tables info @C@/good.h5")
case("table-good-query", 0, "lambda_a", "tables query @C@/good.h5 --no-ratio 1 --fallback error")
for kind in ("flip_coefficient", "flip_field", "flip_fit"):
    case(f"table-{kind}-info", 2, "data checksum mismatch", f"tables info @C@/{kind}.h5")
case("table-flip_coefficient-run", 2, "data checksum mismatch",
     "run @S@/pipelines/scenarios/basal.toml --table @C@/flip_coefficient.h5 --fallback error --out out/x")
case("table-flip_coefficient-query", 2, "data checksum mismatch", "tables query @C@/flip_coefficient.h5 --no-ratio 1 --fallback error")
for t in ("truncated_half", "truncated_99", "truncated_1k", "empty", "not_hdf5"):
    case(f"table-{t}", 2, f"{t}.h5", f"tables info @C@/{t}.h5")
case("table-truncated_half-run", 2, "truncated_half.h5",
     "run @S@/pipelines/scenarios/basal.toml --table @C@/truncated_half.h5 --fallback error --out out/x")
for d in nan_sets:
    for kind in ("nan", "inf"):
        f = kind + ds(d)
        if d in fields:
            case(f"table-{f}-merge", 2, "non-finite", f"tables merge out.h5 @C@/{f}.h5")
        else:
            needle = "non-finite" if d not in ("/surrogate/no_ratio", "/grid/no_ratio", "/grid/mean_pressure", "/points/no_ratio",
                                                "/points/mean_pressure", "/transient/rates") else f"{f}.h5"
            case(f"table-{f}-info", 2, needle, f"tables info @C@/{f}.h5")
case("table-nan_points_fit-query", 2, "non-finite", "tables query @C@/nan_points_fit.h5 --no-ratio 1 --fallback error")
case("table-nan_points_lambda_a-run", 2, "non-finite",
     "run @S@/pipelines/scenarios/heart-rate-severe.toml --table @C@/nan_points_lambda_a.h5 --fallback error --out out/x")
case("table-nan_points_no_media_mean-run", 2, "non-finite",
     "run @S@/pipelines/scenarios/basal.toml --table @C@/nan_points_no_media_mean.h5 --fallback error --out out/x")
case("table-legacy_nan_fit", 2, "data_checksum missing", "tables info @C@/legacy_nan_fit.h5")
ints = {"kink_start_negative": "/surrogate/kink_start", "kink_start_huge": "/surrogate/",
        "line_start_negative": "/surrogate/line_start", "line_start_huge": "/surrogate/",
        "kink_out_of_line": "kink index out of range", "intima_out_of_range": "/mesh/intima_nodes",
        "intima_negative": "/mesh/intima_nodes", "element_node_negative": "/mesh/elements",
        "element_node_huge": "/mesh/elements", "transient_rows_huge": "/transient/rows",
        "transient_rows_negative": "/transient/rows", "structure_circumferential": "/mesh/structure",
        "structure_radial_zero": "/mesh/structure", "structure_media_beyond": "/mesh/structure",
        "tissue_tag": "/mesh/tissue", "tissue_negative": "/mesh/tissue", "variant_index": "/points/",
        "iterations_only": "(complete)",
        "done_flag": "/points/done", "refit_flag": "/surrogate/refit", "fit_c_negative": "c <= 0",
        "unloaded_area_zero": "/points/unloaded_area", "no_ratio_unsorted": "strictly increasing",
        "tissue_no_media": "no media element", "shape_fit": "/points/fit has shape",
        "shape_no_ratio_2d": "/grid/no_ratio", "shape_nodes": "/mesh/nodes", "shape_row_weights": "/transient/row_weights",
        "shape_structure": "/mesh/structure", "shape_huge_dataspace": "larger than",
        "forged_hash": "is not the hash of /parameters/hashed", "stale_checksum": "data checksum mismatch"}
for name, needle in ints.items():
    case(f"table-{name}", 0 if name == "iterations_only" else 2, needle, f"tables info @C@/{name}.h5")
for name in ("kink_start_negative", "intima_out_of_range", "transient_rows_huge", "tissue_no_media", "forged_hash"):
    case(f"table-{name}-run", 2, "--fallback=error",
         f"run @S@/pipelines/scenarios/heart-rate-severe.toml --table @C@/{name}.h5 --fallback error --out out/x")
    case(f"table-{name}-query", 2, f"{name}.h5", f"tables query @C@/{name}.h5 --no-ratio 1 --fallback error")
case("table-kink_start_negative-merge", 2, "/surrogate/kink_start", "tables merge out.h5 @C@/kink_start_negative.h5")
missing = ["/grid/no_ratio", "/grid/mean_pressure", "/grid/variant_pathology", "/grid/variant_regulation",
           "/mesh/nodes", "/mesh/elements", "/mesh/tissue", "/mesh/intima_nodes", "/mesh/structure",
           "/parameters/canonical", "/parameters/json", "/parameters/hashed", "/points/done",
           "/points/sweep_pressure", "/points/sweep_area", "/points/fit", "/points/fit_rms",
           "/points/no_media_mean", "/points/ros_media_mean", "/points/lambda_a_media_mean",
           "/points/unloaded_area", "/points/iterations", "/points/no_ratio", "/points/c_no",
           "/points/lambda_a", "/transient/rates", "/transient/has_weights", "/transient/weights",
           "/transient/rms", "/transient/rows", "/transient/row_weights", "/surrogate/line_start",
           "/surrogate/no_ratio", "/surrogate/coefficients", "/surrogate/refit", "/surrogate/kink_start",
           "/surrogate/kinks", "/mesh", "/points"]
for d in missing:
    case(f"table-missing{ds(d)}", 2, "missing", f"tables info @C@/missing{ds(d)}.h5")
for a in ("schema_version", "parameter_hash", "complete", "vasotone_version", "build_time", "shard"):
    case(f"table-missing_attr_{a}", 2, f"/{a} missing", f"tables info @C@/missing_attr_{a}.h5")
case("table-fifo", 2, "not a regular file", "tables info @C@/fifo")
case("table-fifo-run", 2, "not a regular file",
     "run @S@/pipelines/scenarios/basal.toml --table @C@/fifo --fallback error --out out/x")
# TOML
toml = {"deep_header": "nested deeper than", "deep_array": "nested deeper than", "deep_inline": "nested deeper than",
        "huge_string": "scenario.name", "too_big": "more than the 4 MiB", "binary": "binary.toml",
        "duplicate_key": "duplicate_key.toml", "duplicate_table": "duplicate_table.toml",
        "bad_utf8": "bad_utf8.toml", "nul_bytes": "nul_bytes.toml", "unknown_key": "rate_bpn",
        "wrong_type": "heart.rate_bpm", "huge_number": "huge_number.toml", "si_overflow": "slow_time_step_min",
        "segment_dot": "network.segments.NAME", "segment_comma": "network.segments.NAME",
        "segment_empty": "network.segments.NAME", "scenario_traversal": "scenario.name",
        "scenario_overflow": "slow steps, more than", "scenario_partial_step": "not a whole number",
        "scenario_coupled_tawss": "needs mode"}
for name, needle in toml.items():
    case(f"toml-{name}", 2, needle, f"params --config @C@/{name}.toml")
for name in ("deep_header", "segment_dot", "scenario_traversal", "scenario_overflow"):
    case(f"toml-{name}-run", 2, toml[name], f"run @C@/{name}.toml --out out/x")
case("toml-fifo", 2, "not a regular file", "params --config @C@/fifo")
case("toml-missing", 2, "does not exist", "params --config @C@/no-such-file.toml")
case("toml-directory", 2, "not a regular file", "params --config @C@")
case("set-deep", 2, "nested deeper than", "params --set 'heart.rate_bpm=" + "[" * 200 + "]" * 200 + "'")
case("set-nan-option", 2, "not a finite number", "tables query @C@/good.h5 --no-ratio nan")
case("set-inf-option", 2, "not a finite number", "local sweep --lambda-a=inf")
# grids
grids = {"grid_unsorted": "strictly increasing", "grid_negative": ">= 0", "grid_empty": "at least one",
         "grid_nan": "grid_nan.toml", "grid_unknown": "sweep", "grid_pathology": "stenosed",
         "grid_deep": "nested deeper than", "grid_too_many_points": "more than 1e6"}
for name, needle in grids.items():
    case(f"grid-{name}", 2, needle, f"tables build @C@/{name}.toml --out out/t.h5")
case("grid-fifo", 2, "not a regular file", "tables build @C@/fifo --out out/t.h5")
# CSV
csvs = {"csv_negative": "must pump forward", "csv_nan": "csv_nan.csv", "csv_unsorted": "increase strictly",
        "csv_one_row": "at least two", "csv_text": "not a number", "csv_binary": "csv_binary.csv",
        "csv_one_column": "two comma-separated", "csv_huge": "more than the 64 MiB", "fifo": "not a regular file"}
for name, needle in csvs.items():
    f = name + (".csv" if name != "fifo" else "")
    case(f"csv-{name}", 2, needle, f"global --set heart.waveform_csv=@C@/{f}")
case("csv-dev_zero", 2, "not a regular file", "global --set heart.waveform_csv=/dev/zero")
# resource guards and counts
case("guard-chem-duration", 2, "--allow-long", "local chem --duration-min 1e12")
case("guard-points", 2, "--allow-long", "check consistency --points 2000000000")
case("guard-run-steps-per-beat", 2, "steps or samples a beat",
     "run @S@/pipelines/scenarios/basal.toml --set integration.method=backward-euler --set integration.steps_per_beat=10000000 --out out/x")
case("guard-run-samples-per-beat", 2, "give --allow-long",
     "run @S@/pipelines/scenarios/basal.toml --set integration.samples_per_beat=10000000 --out out/x")
case("guard-points-only", 2, "would check nothing", "check consistency --points-only")
case("guard-slow-steps", 2, "slow steps, more than", "run @S@/pipelines/scenarios/heart-rate-severe.toml --set coupling.slow_time_step_min=1e-9 --out out/x")
case("guard-slow-step-inf", 2, "out of range once converted", "run @S@/pipelines/scenarios/basal.toml --set coupling.slow_time_step_min=1e308 --out out/x")
# I/O layer (issue 27 items 1-3, 6): specs and data that nest, block or never end; recursive output expressions;
# targets that are devices or FIFOs; shell syntax in names (check_case.sh fails a case that leaves a MARK* file);
# a config whose content must not be echoed (NEEDLE "A !! B": A must appear, B must not).
for name in ("sens_deep_header", "sens_deep_key"):
    case(f"io-{name}", 2, f"{name}.toml:3: nested deeper than", f"sensitivity @C@/{name}.toml --out out/s")
case("io-sens-fifo", 2, "not a regular file", "sensitivity @C@/fifo --out out/s")
case("io-sens-dev_zero", 2, "'/dev/zero' is not a regular file", "sensitivity /dev/zero --out out/s")
case("io-sens-directory", 2, "not a regular file", "sensitivity @C@ --out out/s")
case("io-sens-set-deep", 2, "nested deeper than",
     "sensitivity @C@/linear.toml --out out/s --set 'sensitivity.coefficients=" + "[" * 200 + "]" * 200 + "'")
for name in ("calib_deep_header", "calib_deep_key"):
    case(f"io-{name}", 2, f"{name}.toml:2: nested deeper than", f"calibrate @C@/{name}.toml")
# One schema (issue 28 item 3): every TOML input refuses a key or table given twice (toml++) with the reader's
# FILE:LINE:COLUMN message, and parses a choice to its enum with the registry's message.
case("schema-sens-duplicate-key", 2, "sens_duplicate_key.toml:3:", "sensitivity @C@/sens_duplicate_key.toml --out out/s")
case("schema-calib-duplicate-table", 2, "calib_duplicate_table.toml:4:", "calibrate @C@/calib_duplicate_table.toml")
case("schema-grid-duplicate-key", 2, "grid_duplicate_key.toml:2:", "tables build @C@/grid_duplicate_key.toml --out out/t.h5")
case("schema-sens-bad-model", 2, 'sensitivity.model: must be one of "scenario", "ishigami", "linear", got "sobol"',
     "sensitivity @C@/sens_bad_model.toml --out out/s")
case("schema-calib-bad-residual", 2, 'residual: must be one of "relative", "absolute", got "squared"',
     "calibrate @C@/calib_bad_residual.toml")
case("io-calib-fifo-spec", 2, "not a regular file", "calibrate @C@/fifo")
case("io-calib-dev_zero-spec", 2, "'/dev/zero' is not a regular file", "calibrate /dev/zero")
case("io-calib-fifo-data", 2, "calibration data", "calibrate @C@/calib_fifo_data.toml")
case("io-calib-dev_zero-data", 2, "calibration data '/dev/zero' is not a regular file", "calibrate @C@/calib_zero_data.toml")
for name in ("parens", "minus", "sum", "product"):
    case(f"io-expr-{name}", 2, "characters, more than 4096", f"sensitivity @C@/expr_{name}.toml --out out/s")
case("io-expr-deep-short", 2, "nested deeper than 100", "sensitivity @C@/expr_deep_short.toml --out out/s")
case("io-config-secret", 2, "secret_config.toml:1 !! SECRETHASH", "params --config @C@/secret_config.toml")
case("io-config-secret-run", 2, "secret_config.toml:1 !! SECRETHASH",
     "run @S@/pipelines/scenarios/basal.toml --config @C@/secret_config.toml --out out/x")
case("io-calib-secret-data", 2, "unknown column 'root:$6$xxx !! SECRETHASH", "calibrate @C@/calib_secret_data.toml")
case("io-csv-secret", 2, "secret_csv.csv:3: not a number !! SECRETHASH", "global --set heart.waveform_csv=@C@/secret_csv.csv")
case("io-threads-sens", 2, "--threads: 100000 threads, more than the 1024",
     "sensitivity @C@/linear.toml --threads 100000 --out out/s")
case("io-waveform-dev_null", 1, "'/dev/null' is a device", "global --waveform /dev/null")
case("io-waveform-fifo", 1, "fifo' is a FIFO", "global --waveform @C@/fifo")
case("io-waveform-dir", 1, "is a directory", "global --waveform @C@")
case("io-merge-dev_null", 1, "'/dev/null' is a device", "tables merge /dev/null @C@/good.h5")
case("io-merge-fifo", 1, "fifo' is a FIFO", "tables merge @C@/fifo @C@/good.h5")
case("io-build-dev_null", 1, "'/dev/null' is a device", "tables build @S@/pipelines/grids/default.toml --out /dev/null")
case("io-build-no-folder", 1, "the folder 'no/such' does not exist",
     "tables build @S@/pipelines/grids/default.toml --out no/such/t.h5")
case("io-train-symlink", 1, "good_link.h5' is a symbolic link",
     "tables train @S@/pipelines/grids/default.toml --table @C@/good_link.h5")
case("io-run-out-fifo", 1, "is not a directory", "run @S@/pipelines/scenarios/basal.toml --out @C@/fifo")
case("io-sens-out-dev_null", 1, "is not a directory", "sensitivity @C@/linear.toml --out /dev/null")
case("io-calib-out-dev_null", 1, "is not a directory", "calibrate @S@/pipelines/calibration/table4_six.toml --out /dev/null")
case("io-shell-out", 0, "indices.png", "sensitivity @C@/linear.toml --out 'o\"$(touch MARK1)`touch MARK2`'")
case("io-shell-spec-name", 0, "indices.png", "sensitivity @C@/inj*.toml")
# network files (tests/robustness/network_corpus.cpp): exit 2, the message names the block and the key
networks = {"unknown_type": "block 'v0': unknown type 'BloodVesel'",
            "unknown_key": "block 'v0' (BloodVessel): key 'Cc' is not a parameter",
            "missing_key": "block 'v0' (BloodVessel): key 'R_poiseuille' is required",
            "wrong_type": "block 'v0' (BloodVessel): key 'R_poiseuille' must be a number",
            "unknown_top_key": "unknown top-level key 'vessel'",
            "unknown_vessel_key": "vessel 'v0': unknown key 'lenght'",
            "unknown_sim_key": "simulation_parameters: unknown key 'number_of_time_pts'",
            "dangling": "block 'v1': connected to 'OUT9', which is no block",
            "one_sided": "block 'v1' (BloodVessel): has 0 inlet and 1 outlet connections",
            "unused_bc": "block 'EXTRA' (RESISTANCE): is connected 0 times",
            "duplicate_name": "block 'v0': duplicate name",
            "duplicate_id": "vessel 'v1': key 'vessel_id' 0 is also vessel 'v0'",
            "bad_junction_id": "junction 'J0': key 'outlet_vessels': no vessel has vessel_id 7",
            "spans": "block 'OUT2' (PRESSURE): key 't' spans 2",
            "t_unsorted": "block 'IN' (FLOW): key 't' must be strictly increasing",
            "t_length": "block 'IN' (FLOW): key 'Q' has 3 samples but 't' has 2",
            "negative_R": "block 'v0' (BloodVessel): key 'R_poiseuille' must be >= 0",
            "negative_C": "block 'OUT1' (RCR): key 'C' must be >= 0",
            "non_finite": "block 'v0': key 'R_poiseuille' must be finite, got 1e400",
            "nan_text": "\"R_poiseuille\": N",
            "zero_cycles": "key 'number_of_cardiac_cycles' must be in",
            "lossless_loop": "block 'v2' (BloodVessel): key 'R_poiseuille': closes a loop of lossless elements",
            "unsupported_section": "key 'valves': svZeroDSolver's valves are not supported",
            "truncated": "network_truncated.json: not valid JSON",
            "not_json": "network_not_json.json: not valid JSON",
            "empty": "network_empty.json: empty file",
            "deep": "JSON nested deeper than 64 levels",
            "million": "the network has 1000000 blocks, more than the limit of 100000",
            "huge": "more than the 32 MiB"}
case("network-good", 0, "rows written to", "network @C@/network_good.json --csv out.csv")
case("network-good-periodic", 0, "periodic after", "network @C@/network_good.json --periodic --csv out.csv")
for name, needle in networks.items():
    case(f"network-{name}", 2, needle, f"network @C@/network_{name}.json --csv out.csv")
case("network-missing-file", 2, "does not exist", "network @C@/no-such-network.json")
case("network-directory", 2, "is not a regular file", "network @C@")
case("network-csv-unwritable", 1, "--csv", "network @C@/network_good.json --csv /proc/no/such/dir/out.csv")
# The probe of the new surfaces (2026-12-25): no periodic state refused, control characters escaped and long
# messages cut, a table store that is not a folder named.
# (Since the fourth session's D7 a drifting file without a pressure reference is refused before any beat, exit 2;
# the drift check itself is network-inductor-drift below.)
case("network-drifting-periodic", 2, "has no pressure reference", "network @C@/network_drifting.json --periodic --csv out.csv")
case("network-drifting-plain", 0, "rows written to", "network @C@/network_drifting.json --csv out.csv")
case("network-escape-type", 2, "unknown type '\\x1b", "network @C@/network_escape_type.json --csv out.csv")
case("network-escape-type-cut", 2, "more bytes)", "network @C@/network_escape_type.json --csv out.csv")
case("store-not-a-folder", 2, "the table store '/dev/null' is not a folder",
     "run @S@/pipelines/scenarios/basal.toml --tables /dev/null --out out/x")
case("store-missing-folder", 2, "is not a folder", "run @S@/pipelines/scenarios/basal.toml --tables no/such --out out/x")
case("store-build-with-full", 2, "has no effect with --full",
     "run @S@/pipelines/scenarios/basal.toml --full --build-tables --out out/x")
case("store-build-with-table", 2, "has no effect with --table",
     "run @S@/pipelines/scenarios/basal.toml --table @C@/good.h5 --build-tables --out out/x")

# The probe's open defects, closed (2026-12-25 session 2): D6, a network file asking for more work than an hour or
# 4 GiB is refused up front with the estimate; D8, physical upper bounds of two keys and --lambda-a's range.
case("network-long", 2, "give --allow-long to run it anyway", "network @C@/network_long.json --csv out.csv")
case("network-slow-windkessel", 2, "needs 4.61e+09 cycles of 10 steps, more than the limit of 1e8 steps",
     "network @C@/network_slow_windkessel.json --csv out.csv")
# D12 (issue 27's leftover): a key given twice in one JSON object, refused by a key-only SAX pass naming the object.
case("network-duplicate-key", 2, "key 'R_poiseuille' given twice in vessels[0].zero_d_element_values",
     "network @C@/network_duplicate_key.json")
case("network-duplicate-top", 2, "key 'simulation_parameters' given twice in the top-level object",
     "network @C@/network_duplicate_top.json")
case("network-huge-tolerance", 2, "key 'absolute_tolerance' must be <= 1e-2", "network @C@/network_huge_tolerance.json")
case("network-span-overflow", 2, "key 't' spans more than a double holds", "network @C@/network_span_overflow.json")
case("network-long-periodic", 2, "give --allow-long to run it anyway", "network @C@/network_long_periodic.json --periodic")
case("bound-k-lambda", 2, "tone.k_lambda: must be > 0 and <= 10000, got 100000", "params --set tone.k_lambda=1e5")
case("bound-inner-radius", 2, "geometry.inner_radius_mm: must be > 0 and <= 50, got 5550",
     "params --set geometry.inner_radius_mm=5550")
case("bound-lambda-a-sweep", 2, "--lambda-a 2 is outside the SMC's active stretch range", "local sweep --lambda-a 2")

# Issue 27 items 4-7 (crafted /reduced tables, checkpoints, numeric edges, size guards): written as lines.
lines += [
    '# Sealed but implausible values (issue 27, item 4): /reduced of the shipped table edited and resealed, refused by name',
    '# at load (validate_reduced, runtime/reduced/reduced_transient_data.h) in `tables info`, `run` and `tables merge`.',
    'reduced-good-info | 0 | (complete) | tables info @C@/reduced_good.h5',
    'reduced-zero_weights-info | 2 | /reduced/v0/media_weight | tables info @C@/reduced_zero_weights.h5',
    'reduced-zero_weights-run | 2 | /reduced/v0/media_weight | run @S@/pipelines/scenarios/tawss-ramp-up.toml --table @C@/reduced_zero_weights.h5 --out out/x',
    'reduced-int32-info | 2 | has type int32, expected float64 | tables info @C@/reduced_int32.h5',
    'reduced-int32-run | 2 | has type int32, expected float64 | run @S@/pipelines/scenarios/tawss-ramp-up.toml --table @C@/reduced_int32.h5 --fallback error --out out/x',
    'reduced-swapped-info | 2 | weights of another variant | tables info @C@/reduced_swapped.h5',
    'reduced-swapped-run | 2 | /reduced/v0/media_weight | run @S@/pipelines/scenarios/heart-rate-severe.toml --table @C@/reduced_swapped.h5 --fallback error --out out/x',
    'reduced-not_orthonormal-info | 2 | not orthonormal | tables info @C@/reduced_not_orthonormal.h5',
    'reduced-residual_huge-info | 2 | outside [0, 3] | tables info @C@/reduced_residual_huge.h5',
    'reduced-factor_huge-info | 2 | envelope factors | tables info @C@/reduced_factor_huge.h5',
    'reduced-spacing_edited-info | 2 | training envelope was edited | tables info @C@/reduced_spacing_edited.h5',
    'reduced-negative_mass-info | 2 | negative lumped mass | tables info @C@/reduced_negative_mass.h5',
    'reduced-steady_shifted-info | 2 | /reduced/v0/steady | tables info @C@/reduced_steady_shifted.h5',
    'reduced-unregulated-info | 2 | no tone regulation | tables info @C@/reduced_unregulated.h5',
    'reduced-incomplete-info | 2 | a reduced model belongs to a complete table | tables info @C@/reduced_incomplete.h5',
    '# `tables merge` keeps a valid /reduced or refuses (never drops it with exit 0).',
    'merge-reduced-keep-fe | 0 | with the reduced transient model of 2 variants | tables merge out.h5 @C@/reduced_good.h5 @C@/reduced_good.h5',
    'merge-reduced-differ | 2 | carry different reduced transient models | tables merge out.h5 @C@/reduced_good.h5 @C@/reduced_other_training.h5',
    'merge-reduced-invalid | 2 | /reduced/v0/media_weight | tables merge out.h5 @C@/reduced_zero_weights.h5',
    'merge-reduced-incomplete | 2 | a reduced model belongs to a complete table | tables merge out.h5 @C@/reduced_incomplete.h5',
    '# --fallback error with a table without /reduced: a transient step the lag model cannot vouch for is refused; other',
    '# fallbacks say that the lag model answers.',
    'fallback-error-no-reduced | 1 | cannot vouch for | run @S@/pipelines/scenarios/tawss-ramp-up.toml --table @C@/good.h5 --fallback error --out out/x',
    'fallback-note-no-reduced | 0 | has no reduced transient model | run @S@/pipelines/scenarios/tawss-ramp-up.toml --table @C@/good.h5 --set coupling.table_transient_tolerance=1 --out out/x',
    '# Sealed implausible steady values: lumen laws negative or overflowing over the sweep, lag weights not summing to 1,',
    '# variants mislabelled (items 4, 7).',
    'table-surrogate_negative_area-info | 2 | is not positive | tables info @C@/surrogate_negative_area.h5',
    'table-surrogate_negative_area-run | 2 | is not positive | run @S@/pipelines/scenarios/basal.toml --table @C@/surrogate_negative_area.h5 --fallback error --out out/x',
    'table-surrogate_infinite_area-info | 2 | is not finite | tables info @C@/surrogate_infinite_area.h5',
    'table-transient_weights_zero-info | 2 | weights sum to | tables info @C@/transient_weights_zero.h5',
    'table-variants_swapped-info | 2 | variants swapped or mislabelled | tables info @C@/variants_swapped.h5',
    '# Sensitivity checkpoints (item 5): values parsed strictly, foreign or old checkpoints refused naming what differs.',
    "ck-garbage | 2 | 'garbage' is not a finite decimal number | sensitivity @C@/ck_spec.toml --out @C@/ck_garbage --no-plot",
    "ck-dash | 2 | '-' is not a finite decimal number | sensitivity @C@/ck_spec.toml --out @C@/ck_dash --no-plot",
    "ck-hex | 2 | '0x10' is not a finite decimal number | sensitivity @C@/ck_spec.toml --out @C@/ck_hex --no-plot",
    "ck-nan | 2 | 'nan' is not a finite decimal number | sensitivity @C@/ck_spec.toml --out @C@/ck_nan --no-plot",
    'ck-index | 2 | not a record | sensitivity @C@/ck_spec.toml --out @C@/ck_index --no-plot',
    'ck-v1 | 2 | older vasotone | sensitivity @C@/ck_spec.toml --out @C@/ck_v1 --no-plot',
    'ck-foreign | 2 | differs in the Ishigami a, b | sensitivity @C@/ck_other_spec.toml --out @C@/ck_good --no-plot',
    '# Numeric edges (item 7) and resource guards (item 6, the --allow-long pattern).',
    'sens-variance-overflow | 1 | overflows | sensitivity @C@/sens_overflow.toml --out out/s --no-plot',
    'cal-weights-overflow | 2 | larger than 1e150 | calibrate @C@/cal_weights.toml',
    'guard-sens-samples | 2 | --allow-long | sensitivity @C@/sens_huge_n.toml --out out/s --no-plot',
    'guard-cal-curves | 2 | --allow-long | calibrate @C@/cal_curves.toml',
    'guard-run-steps | 2 | --allow-long | run @C@/scenario_million_steps.toml --out out/x',
]
# ---- Studies on a network file (issue 25 item 4, helper netscen): [network] file and the segments that make its
# vessels active; the configs are tests/robustness/network_file/*.toml (relative paths to pipelines/networks/).
NF = "@S@/tests/robustness/network_file"
lines.append("# Network files in studies: a segment that is no vessel of the file, a key a file vessel does not take, a")
lines.append("# missing or broken file, a file without inflow; the good file and a two-vessel study on the table path.")
case("netfile-good-global", 0, "TAWSS", f"global --config {NF}/paper-active.toml")
case("netfile-good-run", 0, "tau_b", f"run @S@/pipelines/scenarios/basal.toml --config {NF}/paper-active.toml --out out/x")
case("netfile-two-active-run", 0, "tau_b", "run @S@/pipelines/studies/two-active-file.toml --fallback error --out out/x")
case("netfile-unknown-vessel", 2, "network.segments.nosuch: ", f"global --config {NF}/unknown-vessel.toml")
case("netfile-unknown-vessel-run", 2, "network.segments.nosuch: ",
     f"run @S@/pipelines/scenarios/basal.toml --config {NF}/unknown-vessel.toml --out out/x")
case("netfile-boundary-condition", 2, "network.segments.heart: block 'heart' is of type FLOW",
     f"global --config {NF}/boundary-condition.toml")
case("netfile-junction", 2, "network.segments.active_inlet: ", f"global --config {NF}/junction.toml")
case("netfile-active-kind", 2, "network.segments.a: block 'a' is of type ActiveVessel", f"global --config {NF}/active-kind.toml")
case("netfile-from-key", 2, "network.segments.active.from: not used with network.file", f"global --config {NF}/from-key.toml")
case("netfile-inactive", 2, "network.segments.active.active: ", f"global --config {NF}/inactive.toml")
case("netfile-missing-file", 2, "does not exist", f"global --config {NF}/missing-file.toml")
case("netfile-broken-json", 2, "not valid JSON", f"global --config {NF}/broken-json.toml")
case("netfile-no-flow", 2, "has no FLOW boundary condition", f"global --config {NF}/no-flow.toml")
case("netfile-waveform", 2, "heart.waveform_csv: not used with network.file", f"global --config {NF}/waveform.toml")
case("netfile-units", 2, "network.file_units: must be one of", f"global --config {NF}/units.toml")
case("netfile-set-unknown", 2, "network.segments.nosuch: ",
     "global --set network.file=@S@/pipelines/networks/paper.json --set network.segments.nosuch.active=true")
case("netfile-set-default-dropped", 0, "TAWSS",
     "global --set network.file=@S@/pipelines/networks/paper.json --set network.segments.active.active=true")
case("netfile-systemic-no-tables", 2, "segment 'carotid_common_left' (artery common-carotid): no table",
     "run @S@/pipelines/studies/systemic.toml --fallback error --out out/x")
# ---- end of the network-file block
# The fourth session's probe (2026-12-25), its open items closed. D2: `global` guards the steps a beat as `run` does.
case("guard-global-steps-per-beat", 2, "10000000 steps or samples a beat (integration.steps_per_beat)",
     "global --set integration.method=backward-euler --set integration.steps_per_beat=10000000")
case("guard-global-samples-per-beat", 2, "give --allow-long", "global --set integration.samples_per_beat=10000000")
case("guard-global-radau-file", 2, "10000000 steps or samples a beat (integration.radau_steps_per_beat)",
     "global --config @S@/pipelines/studies/two-active-file.toml --set integration.method=radau-iia "
     "--set integration.radau_steps_per_beat=10000000")
case("guard-global-allow-long", 0, "periodic after",
     "global --set integration.method=backward-euler --set integration.steps_per_beat=100001 --allow-long")
# D7: no pressure reference (FLOW at every end): --periodic refused, a plain run's level from the initial condition;
# a file in a study refused (and a file of two unconnected networks, D11).
case("network-no-reference-periodic", 2, "has no pressure reference (no PRESSURE, RESISTANCE, RCR or CORONARY",
     "network @C@/network_flow_both_ends.json --periodic --csv out.csv")
case("network-no-reference-plain", 0, "rows written to", "network @C@/network_flow_both_ends.json --csv out.csv")
case("network-inductor-drift", 1, "no periodic state", "network @C@/network_inductor_drift.json --periodic --csv out.csv")
case("netfile-unreferenced", 2, "unreferenced.json': the network of ", f"global --config {NF}/unreferenced.toml")
case("netfile-unreferenced-run", 2, "has no pressure reference",
     f"run @S@/pipelines/scenarios/basal.toml --config {NF}/unreferenced.toml --out out/x")
case("netfile-disconnected", 2, "disconnected.json': the file holds 2 unconnected networks ('iso' is not connected",
     f"global --config {NF}/disconnected.toml")
# D11: input errors, not solver failures.
case("surrogate-opposite-signs", 2, "--surrogate: a = -1.7 cm^2 and b = 1.6 have opposite signs",
     "global --surrogate -1.7,1.6,73,0.27")
case("surrogate-zero-area", 2, "--surrogate: the area at p = 0", "global --surrogate 0,1.6,73,0")
case("surrogate-negative-area", 2, "--surrogate: the area at p = 0", "global --surrogate 1.7,1.6,73,-1")
case("bound-heart-rate-huge", 2, "heart.rate_bpm: must be >= 10 and <= 600, got 1e+308", "global --set heart.rate_bpm=1e308")
case("bound-heart-rate-tiny", 2, "heart.rate_bpm: must be >= 10 and <= 600", "global --set heart.rate_bpm=1e-300")
case("bound-heart-rate-schedule", 2, "scenario.heart_rate_bpm[5]: must be >= 10 and <= 600, got 1000000",
     "run @S@/pipelines/scenarios/heart-rate-healthy.toml --set scenario.heart_rate_bpm=[60,60,120,120,180,1e6] --out out/x")
# D12: messages. An unsigned overflow named as written; vasotone's range text for options; bytes that are not UTF-8
# escaped; a config file's inline artery key named by the file, not as a --set.
case("network-uint-overflow", 2, "key 'number_of_time_pts_per_cardiac_cycle' must be in [2, 10000000], got 18446744073709551615",
     "network @C@/network_uint_overflow.json")
case("option-range-text", 2, "--periodic-tolerance: must be >= 1e-15 and <= 1, got 1e-300",
     "network @C@/network_good.json --periodic --periodic-tolerance 1e-300")
case("message-not-utf8", 2, "--set heart.\\xff=70", "params --set $'heart.\\xff=70'")
case("config-inline-artery-key", 2,
     "segment_bogus.toml: network.segments.active.geometry.bogus: unknown key 'bogus' in [geometry] !! --set",
     "params --config @C@/segment_bogus.toml")
# D13: a store with two tables of one hash refused naming both; a --csv onto the network file refused.
case("store-two-tables-one-hash", 2, "holds 2 tables of the parameter hash",
     "run @S@/pipelines/scenarios/basal.toml --tables @C@/store_two --fallback error --out out/x")
case("network-csv-onto-input", 2, "is the network file itself",
     "network @C@/network_csv_self.json --csv @C@/./network_csv_self.json")
open(__import__("os").path.join(__import__("os").path.dirname(__file__), "cases.txt"), "w").write("\n".join(lines) + "\n")
print(sum(1 for l in lines if l and not l.startswith("#")), "cases")
