#pragma once
// SI inside the code; config keys speak the paper's units. These factors convert a value given in the
// unit named by a key into SI (multiply) — once, at the boundary.
namespace vasotone::units {
inline constexpr double mmHg = 133.322387415;          // Pa
inline constexpr double kPa = 1e3;                     // Pa
inline constexpr double MPa = 1e6;                     // Pa
inline constexpr double mPa_s = 1e-3;                  // Pa s
inline constexpr double mm = 1e-3;                     // m
inline constexpr double cm = 1e-2;                     // m
inline constexpr double um = 1e-6;                     // m
inline constexpr double cm2 = 1e-4;                    // m^2
inline constexpr double mL = 1e-6;                     // m^3
inline constexpr double L = 1e-3;                      // m^3
inline constexpr double minute = 60.0;                 // s
inline constexpr double bpm = 1.0 / 60.0;              // Hz
inline constexpr double nM = 1e-6;                     // mol/m^3
inline constexpr double um2_per_s = 1e-12;             // m^2/s
inline constexpr double mmHg_s_per_mL = mmHg / mL;     // Pa s / m^3
inline constexpr double mL_per_mmHg = mL / mmHg;       // m^3 / Pa
inline constexpr double mL_per_s = mL;                 // m^3/s
inline constexpr double per_nM_per_s = 1.0 / nM;       // m^3/(mol s)
inline constexpr double nM_per_s = nM;                 // mol/(m^3 s)
inline constexpr double nM_per_s_per_Pa = nM;          // mol/(m^3 s Pa)
inline constexpr double pi = 3.14159265358979323846;
}  // namespace vasotone::units
