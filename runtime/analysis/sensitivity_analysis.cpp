// The analysis driver of `vasotone sensitivity`: runs, checkpoint, failure policy, estimates, and the
// report (JSON, text, HDF5). runtime/analysis/sensitivity_analysis.h.
#include "runtime/analysis/sensitivity_analysis.h"

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>
#include <thread>
#include <utility>

#include <filesystem>

#include <fmt/format.h>

#include "common/atomic_file.h"
#include "common/errors.h"
#include "common/hash.h"
#include "common/input_file.h"
#include "common/stopwatch.h"
#include "common/table/table_io.h"
#include "common/worker_threads.h"
#include "common/text.h"

namespace vasotone::sensitivity {

namespace {

constexpr const char* kCheckpointMagic = "vasotone-sensitivity-checkpoint 2";  // 2: named inputs, content hashes
constexpr const char* kCheckpointMagicV1 = "vasotone-sensitivity-checkpoint 1 ";
using CheckpointInputs = std::vector<std::pair<std::string, std::string>>;  // (what, its hash)

std::string file_text(const std::string& path) {
  return read_bounded_file(path, "checkpoint", kMaxCheckpointBytes);  // regular, bounded
}

// Everything a run value depends on, except N (run r is the same run for every N: the Sobol' points are a
// prefix and runs are ordered row by row, so a checkpoint also serves a larger N), as named content hashes
// (FNV-1a 64, common/table/table_io.h): files by their bytes (the scenario, and in AnalysisOptions::inputs the files its
// parameters name and the table's data checksum), the rest by its canonical text.
CheckpointInputs checkpoint_inputs(const Spec& s, const AnalysisOptions& o) {
  CheckpointInputs in;
  auto add = [&in](const std::string& name, const std::string& text) { in.push_back({name, hash::fnv1a_hex(text)}); };
  add("model", to_string(s.model));  // the name: the hash of a checkpoint written when it was a string
  if (s.model == SensitivityModel::Scenario)
    add("the scenario file " + s.scenario, file_text(s.scenario));
  else
    add("the Ishigami a, b", text::exact(s.ishigami_a) + " " + text::exact(s.ishigami_b));
  std::string c;
  for (double x : s.coefficients) c += text::exact(x) + "\n";
  add("coefficients", c);
  std::string sets;
  for (const auto& v : s.set) sets += v + "\n";
  add("sensitivity.set", sets);
  for (const auto& p : s.parameters)
    add("parameter " + p.key,
        p.set + " " + std::to_string(static_cast<int>(p.dist.kind)) + " " + text::exact(p.dist.a) + " " + text::exact(p.dist.b));
  for (const auto& out : s.outputs) add("output " + out.name, out.expression);
  for (const auto& x : o.inputs) in.push_back(x);
  add("the model's context", o.context);
  for (auto& x : in)
    for (char& ch : x.first)
      if (ch == '\n' || ch == '\r') ch = ' ';
  return in;
}

std::string checkpoint_key(const CheckpointInputs& in) {
  std::string k;
  for (const auto& x : in) k += x.first + "=" + x.second + "\n";
  return hash::fnv1a_hex(k);
}

// The header: the magic with the key, then one line "input HASH NAME" per input (what a refusal names).
std::string checkpoint_header(const std::string& key, const CheckpointInputs& in) {
  std::string h = std::string(kCheckpointMagic) + " " + key + "\n";
  for (const auto& x : in) h += "input " + x.second + " " + x.first + "\n";
  return h;
}

// InputError naming the inputs whose hashes differ from the header's (in = this analysis's).
[[noreturn]] void refuse_foreign_checkpoint(const std::string& path, std::istringstream& header,
                                            const CheckpointInputs& in) {
  CheckpointInputs theirs;
  std::string line;
  while (std::getline(header, line) && line.rfind("input ", 0) == 0) {
    const std::size_t sp = line.find(' ', 6);
    if (sp != std::string::npos) theirs.push_back({line.substr(sp + 1), line.substr(6, sp - 6)});
  }
  std::string differs;
  for (const auto& x : in) {
    const auto it = std::find_if(theirs.begin(), theirs.end(), [&](const auto& t) { return t.first == x.first; });
    if (it == theirs.end() || it->second != x.second) differs += (differs.empty() ? "" : ", ") + x.first;
  }
  for (const auto& t : theirs)
    if (std::none_of(in.begin(), in.end(), [&](const auto& x) { return x.first == t.first; }))
      differs += (differs.empty() ? "" : ", ") + t.first + " (not an input of this analysis)";
  throw InputError("checkpoint " + path + " belongs to another analysis: it differs in " +
                   (differs.empty() ? std::string("its key") : differs) + "; delete it or give another --out");
}

// A number of a checkpoint record, strictly: decimal digits with an optional sign, point and exponent, the whole
// token, finite ("garbage", "-", "0x10", "nan", "1e999" are refused).
bool strict_double(const std::string& t, double& v) {
  std::size_t i = 0, digits = 0;
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  for (; i < t.size() && std::isdigit(static_cast<unsigned char>(t[i])); ++i) ++digits;
  if (i < t.size() && t[i] == '.')
    for (++i; i < t.size() && std::isdigit(static_cast<unsigned char>(t[i])); ++i) ++digits;
  if (digits == 0) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    std::size_t e = 0;
    for (; i < t.size() && std::isdigit(static_cast<unsigned char>(t[i])); ++i) ++e;
    if (e == 0) return false;
  }
  if (i != t.size()) return false;
  char* end = nullptr;
  v = std::strtod(t.c_str(), &end);
  return end == t.c_str() + t.size() && std::isfinite(v);
}

bool strict_index(const std::string& t, long& r) {
  if (t.empty() || t.size() > 10 || t.find_first_not_of("0123456789") != std::string::npos) return false;
  r = std::stol(t);
  return r <= std::numeric_limits<int>::max();
}

std::string describe_run(int run, int d) {
  const int j = run / (d + 2), k = run % (d + 2);
  return "run " + std::to_string(run) + " (base row " + std::to_string(j) + ", " +
         (k == 0 ? std::string("A") : k == 1 ? std::string("B") : "A_B^" + std::to_string(k - 1)) + ")";
}

// Reads the records of one checkpoint file into a (a partial last line is dropped; runs already known are kept as
// they are) and returns those lines. InputError if the file belongs to another analysis (naming the inputs that
// differ) or a complete record is malformed (naming the line).
std::vector<std::string> read_checkpoint(const std::string& path, const std::string& key,
                                         const CheckpointInputs& inputs, Analysis& a, int K, int* added) {
  std::vector<std::string> keep;
  if (!std::filesystem::exists(path)) return keep;
  std::string text = file_text(path);
  text.resize(text.rfind('\n') == std::string::npos ? 0 : text.rfind('\n') + 1);
  if (text.empty()) return keep;
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  if (line.rfind(kCheckpointMagicV1, 0) == 0)
    throw InputError("checkpoint " + path +
                     " was written by an older vasotone (its key did not cover the files the "
                     "spec names nor the table's data): delete it or give another --out");
  if (line != std::string(kCheckpointMagic) + " " + key) refuse_foreign_checkpoint(path, in, inputs);
  int number = 1;
  auto bad = [&](const std::string& what) {
    throw InputError("checkpoint " + path + " line " + std::to_string(number) + ": " + what +
                     " (damaged or edited: delete it or give another --out)");
  };
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line.rfind("input ", 0) == 0) continue;
    std::istringstream ls(line);
    std::string index, what;
    long r = -1;
    if (!(ls >> index >> what) || !strict_index(index, r))
      bad("not a record \"RUN ok VALUES\" or \"RUN failed MESSAGE\"");
    if (what == "ok") {
      std::vector<double> y(static_cast<std::size_t>(K));
      for (auto& v : y) {
        std::string t;
        if (!(ls >> t)) bad(std::to_string(K) + " values expected");
        if (!strict_double(t, v)) bad("value '" + t.substr(0, 40) + "' is not a finite decimal number");
      }
      std::string extra;
      if (ls >> extra) bad("more than " + std::to_string(K) + " values");
      keep.push_back(line);
      if (r < a.runs() && a.status[r] == 0) {
        for (int k = 0; k < K; ++k) a.y[static_cast<std::size_t>(r) * K + k] = y[k];
        a.status[r] = 1;
        ++*added;
      }
    } else if (what == "failed") {
      keep.push_back(line);
      std::string msg;
      std::getline(ls, msg);
      if (r < a.runs() && a.status[r] == 0) {
        a.status[r] = 2;
        a.failure[r] = msg.empty() ? msg : msg.substr(1);
        ++*added;
      }
    } else {
      bad("record kind '" + what.substr(0, 40) + "' is neither ok nor failed");
    }
  }
  return keep;
}

// The checkpoint file of a rank: DIR/checkpoint.txt for rank 0, DIR/checkpoint.K.txt for rank K.
std::string rank_checkpoint(const std::string& main, int rank) {
  if (rank == 0) return main;
  const std::filesystem::path p(main);
  return (p.parent_path() / (p.stem().string() + "." + std::to_string(rank) + p.extension().string())).string();
}

// The main checkpoint and every rank's (of this or an earlier, differently split analysis).
std::vector<std::string> checkpoint_files(const std::string& main) {
  std::vector<std::string> files{main};
  const std::filesystem::path p(main);
  const std::string stem = p.stem().string() + ".", ext = p.extension().string();
  std::error_code ec;
  for (const auto& e : std::filesystem::directory_iterator(p.parent_path().empty() ? "." : p.parent_path(), ec)) {
    const std::string n = e.path().filename().string();
    if (n.size() > stem.size() + ext.size() && n.rfind(stem, 0) == 0 && n.compare(n.size() - ext.size(), ext.size(), ext) == 0 &&
        n.find_first_not_of("0123456789", stem.size()) == n.size() - ext.size())
      files.push_back(e.path().string());
  }
  std::sort(files.begin() + 1, files.end());
  return files;
}

// Writes `path` anew with the header and the given records (common/atomic_file.h: a fresh temporary, never
// a planted one), and opens it for appending.
AppendFile rewrite_checkpoint(const std::string& path, const std::string& header, const std::vector<std::string>& keep) {
  std::string text = header;
  for (const auto& l : keep) text += l + "\n";
  write_file_atomically(path, "--out: checkpoint", text);
  return AppendFile(path, "--out: checkpoint");
}

struct Progress {
  std::chrono::steady_clock::time_point start = std::chrono::steady_clock::now(), last = start;
  int done = 0, todo = 0, total = 0, already = 0;
  std::string label;
  void line(const std::function<void(const std::string&)>& out, bool force) {
    const auto now = std::chrono::steady_clock::now();
    if (!out || (!force && now - last < std::chrono::seconds(2))) return;
    last = now;
    const double el = std::chrono::duration<double>(now - start).count();
    const double rate = el > 0 ? done / el : 0;
    out(fmt::format("{}{}/{} runs ({:.1f} %), {:.2f} runs/s, elapsed {}, ETA {}", label, already + done, total,
                    100.0 * (already + done) / total, rate, text::duration(el),
                    rate > 0 ? text::duration((todo - done) / rate) : "?"));
  }
};

void fill_samples(Analysis& a) {
  const int d = a.design.d;
  a.x.resize(static_cast<std::size_t>(a.runs()) * d);
  for (int r = 0; r < a.runs(); ++r) {
    const std::vector<double> u = a.design.unit_point(r);
    for (int i = 0; i < d; ++i) a.x[static_cast<std::size_t>(r) * d + i] = a.spec.parameters[i].dist.from_unit(u[i]);
  }
}

// Runs every run not yet done; threads take them in index order. Returns the first failure under "stop".
int run_all(Analysis& a, const SampleModel& model, const AnalysisOptions& o, AppendFile* ck) {
  const int d = a.design.d, K = static_cast<int>(a.spec.outputs.size());
  const bool stop_on_failure = a.spec.on_failure == OnFailure::Stop;
  std::atomic<int> next{0};
  std::atomic<bool> stop{false};
  int first_failure = -1;
  std::exception_ptr write_error;  // a checkpoint that cannot be written (disk full) stops every thread
  std::mutex m;
  Progress pr;
  for (int r = 0; r < a.runs(); ++r) {
    if (r % o.ranks != o.rank) continue;
    ++pr.total;
    pr.already += a.status[r] != 0;
  }
  pr.todo = pr.total - pr.already;
  pr.label = o.ranks > 1 ? "sensitivity (rank " + std::to_string(o.rank) + "): " : "sensitivity: ";
  auto worker = [&] {
    for (;;) {
      if (stop) return;
      const int r = next++;
      if (r >= a.runs()) return;
      if (a.status[r] != 0 || r % o.ranks != o.rank) continue;
      std::vector<double> x(a.x.begin() + static_cast<std::ptrdiff_t>(r) * d, a.x.begin() + static_cast<std::ptrdiff_t>(r + 1) * d);
      std::vector<double> y;
      std::string err;
      try {
        y = model(x);
        for (double v : y)
          if (!std::isfinite(v)) err = "an output is not finite (" + text::exact(v) + ")";
        if (err.empty() && static_cast<int>(y.size()) != K) err = "wrong number of outputs";
      } catch (const std::exception& e) {
        err = e.what();
        if (err.empty()) err = "failed";
      }
      for (char& c : err)
        if (c == '\n') c = ' ';
      std::lock_guard<std::mutex> lock(m);
      std::string record = std::to_string(r);
      if (err.empty()) {
        for (int k = 0; k < K; ++k) a.y[static_cast<std::size_t>(r) * K + k] = y[k];
        a.status[r] = 1;
        record += " ok";
        for (double v : y) record += " " + text::exact(v);
      } else {
        a.status[r] = 2;
        a.failure[r] = err;
        record += " failed " + err;
        if (o.progress) o.progress("sensitivity: " + describe_run(r, d) + " failed: " + err);
        if (stop_on_failure) {
          stop = true;
          if (first_failure < 0 || r < first_failure) first_failure = r;
        }
      }
      try {
        if (ck && !write_error) ck->append(record + "\n");
      } catch (const std::exception&) {
        write_error = std::current_exception();
        stop = true;
      }
      ++pr.done;
      pr.line(o.progress, false);
    }
  };
  run_on_threads(
      o.threads, [&](int) { worker(); }, o.progress);
  if (write_error) std::rethrow_exception(write_error);
  pr.line(o.progress, true);
  return first_failure;
}

}  // namespace

Analysis run_analysis(const Spec& spec, const SampleModel& model, const AnalysisOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  Analysis a;
  a.spec = spec;
  const int d = static_cast<int>(spec.parameters.size()), K = static_cast<int>(spec.outputs.size());
  a.design = make_saltelli_design(d, spec.base_samples);
  fill_samples(a);
  a.y.assign(static_cast<std::size_t>(a.runs()) * K, std::numeric_limits<double>::quiet_NaN());
  a.status.assign(static_cast<std::size_t>(a.runs()), 0);
  a.failure.assign(static_cast<std::size_t>(a.runs()), "");
  AppendFile ck;
  const CheckpointInputs inputs = checkpoint_inputs(spec, o);
  const std::string key = checkpoint_key(inputs);
  if (!o.checkpoint.empty()) {
    // Every rank reads every file; then each rewrites its own (after all have read: barrier).
    const std::string mine = rank_checkpoint(o.checkpoint, o.rank);
    std::vector<std::string> keep;
    for (const auto& f : checkpoint_files(o.checkpoint)) {
      auto lines = read_checkpoint(f, key, inputs, a, K, &a.resumed);
      if (f == mine) keep = std::move(lines);
    }
    if (o.barrier) o.barrier();
    ck = rewrite_checkpoint(mine, checkpoint_header(key, inputs), keep);
  } else if (o.ranks > 1) {
    throw InputError("sensitivity: MPI ranks exchange their runs through the checkpoint files: give a checkpoint");
  }
  if (a.resumed > 0 && o.progress)
    o.progress("sensitivity: resumed " + std::to_string(a.resumed) + " finished runs from " + o.checkpoint);
  // A failure read from the checkpoint stops a "stop" analysis too (the run would fail again: runs are
  // deterministic).
  int failure = -1;
  for (int r = 0; r < a.runs() && spec.on_failure == OnFailure::Stop; ++r)
    if (a.status[r] == 2) failure = failure < 0 ? r : failure;
  if (failure < 0) failure = run_all(a, model, o, o.checkpoint.empty() ? nullptr : &ck);
  if (o.ranks > 1) {  // gather: every rank reads the runs of the others from their checkpoint files
    ck.close();
    if (o.barrier) o.barrier();
    int gathered = 0;
    for (const auto& f : checkpoint_files(o.checkpoint)) read_checkpoint(f, key, inputs, a, K, &gathered);
    for (int r = 0; r < a.runs() && spec.on_failure == OnFailure::Stop; ++r)
      if (a.status[r] == 2 && (failure < 0 || r < failure)) failure = r;
    for (int r = 0; r < a.runs() && failure < 0; ++r)
      if (a.status[r] == 0) throw SolverError("sensitivity: run " + std::to_string(r) + " was not run by any rank");
  }
  for (char s : a.status) a.failed += s == 2;
  if (failure >= 0)
    throw SolverError("sensitivity: " + describe_run(failure, d) + " failed: " + a.failure[failure] + "; stopped (" +
                      std::to_string(a.failed) + " failed run(s); finished runs are kept in the checkpoint; "
                      "sensitivity.on_failure = \"exclude\" leaves out the base rows of failed runs)");
  a.use_row.assign(static_cast<std::size_t>(spec.base_samples), 1);
  for (int r = 0; r < a.runs(); ++r)
    if (a.status[r] != 1) a.use_row[r / (d + 2)] = 0;
  for (char u : a.use_row) a.excluded_rows += u == 0;
  for (int k = 0; k < K; ++k) {
    std::vector<double> yk(static_cast<std::size_t>(a.runs()), 0.0);
    for (int r = 0; r < a.runs(); ++r) yk[r] = a.use_row[r / (d + 2)] ? a.y[static_cast<std::size_t>(r) * K + k] : 0.0;
    try {
      a.indices.push_back(estimate(d, spec.base_samples, yk, a.use_row, spec.estimator));
    } catch (const SolverError& e) {
      throw SolverError("sensitivity: output '" + spec.outputs[static_cast<std::size_t>(k)].name + "': " + e.what());
    }
  }
  a.wall_seconds = seconds_since(t0);
  return a;
}

}  // namespace vasotone::sensitivity
