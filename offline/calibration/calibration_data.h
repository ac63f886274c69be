#pragma once
// Measured pressure-area or pressure-radius curves for `vasotone calibrate` (docs/calibration.md section 1).
//
// CSV, one header line naming the columns with their units, then one data point per line ('#' starts a
// comment line, blank lines are skipped):
//   pressure_mmHg | pressure_kPa | pressure_Pa      required, one of
//   area_cm2 | area_mm2 | area_m2 | radius_mm | radius_cm | radius_m    required, exactly one of
//   lambda_a     optional: the uniform SMC active stretch of the point's curve (constant along a curve)
//   curve        optional: curve id (text); without it the curves are the distinct lambda_a values
//   weight       optional: weight of the point in the objective (> 0, default 1)
// Within a curve the pressure must increase strictly, in file order. Every mistake throws InputError
// naming the file and the line ("data.csv:7: area_cm2 is not a finite number ('nan')").
#include <limits>
#include <string>
#include <vector>

namespace vasotone::offline {

enum class Observable { Area, Radius };

struct DataPoint {
  double pressure = 0.0;  // Pa
  double value = 0.0;     // m^2 (area) or m (radius)
  double weight = 1.0;
  int line = 0;           // 1-based line in the file
};

struct DataCurve {
  std::string id;  // the curve column, else the lambda_a value as written in the file
  double lambda_a = std::numeric_limits<double>::quiet_NaN();  // NaN: no lambda_a column (the spec says)
  std::vector<DataPoint> points;
};

struct CalibrationData {
  std::string path;
  Observable observable = Observable::Area;
  std::string pressure_column, value_column;  // as in the header, e.g. "pressure_mmHg", "area_cm2"
  double pressure_unit = 1.0, value_unit = 1.0;  // SI value = file value * unit
  std::vector<DataCurve> curves;  // in order of first appearance
  int last_line = 0;              // last data line
  int num_points() const;
};

// `origin` names the data in messages (the file path).
CalibrationData parse_calibration_csv(const std::string& text, const std::string& origin);
CalibrationData read_calibration_csv(const std::string& path);

}  // namespace vasotone::offline
