// What a number in a pneumo file can mean: the ranges the readers of formats.md's files (and
// pneumo's own) enforce beyond finiteness and sign. They are far outside any pneumatic servo
// axis, so that a real file never meets them; a value beyond them is a wrong unit, a wrong field
// or a hostile file, and would reach the solvers and simulations as overflow, an endless loop or
// an allocation of absurd size.
#pragma once

#include <cstddef>

namespace pneumo::model::limits {

// Pressures: pneumatic components are rated to 16 bar at most; 100 bar is hydraulics or a unit
// error (a log in kPa written as Pa).
inline constexpr double kMaxPressurePa = 1.0e7;
inline constexpr const char* kPressureWhy = "absolute pressure up to 100 bar: pneumatic "
                                            "components are rated to 16 bar";
// Geometry: a cylinder of 10 m stroke, 1 m^2 piston (1.13 m bore), 1 m^3 of dead volume.
inline constexpr double kMaxStrokeM = 10.0;
inline constexpr double kMaxAreaM2 = 1.0;
inline constexpr double kMaxVolumeM3 = 1.0;
// Mechanics: 10 t moving, forces up to 1 MN (100 bar on 1 m^2 is 1 MN).
inline constexpr double kMaxMassKg = 1.0e4;
inline constexpr double kMaxForceN = 1.0e6;
inline constexpr double kMaxViscousNsPerM = 1.0e6;
// Gas: r of air is 287 J/(kg K), of hydrogen 4124; temperatures of a working machine.
inline constexpr double kMinGasConstant = 100.0, kMaxGasConstant = 1.0e4;
inline constexpr double kMaxTemperatureK = 1000.0;
// Flow: the paper rig's valve passes 8.3 g/s fully open; 1 kg/s (or 1 kg/s per volt) is 120
// times that. A flow polynomial that reaches it on [exhaust, supply] is a wrong unit or fit.
inline constexpr double kMaxFlowKgPerS = 1.0;
inline constexpr double kMaxFlowGainKgPerSV = 1.0;
// Flow polynomials: the paper's are of degree 5; in powers of p / 1 bar on [1, 7] bar a degree
// above 10 multiplies its last coefficient by 7^11 = 2e9, and the sum is cancellation.
inline constexpr std::size_t kMaxFlowCoefficients = 11;
// psi "is positive" (formats.md). A least-squares fit of a psi that vanishes at an edge of the
// pressure range (filling at supply, emptying at exhaust) dips a little below zero there:
// physics.md's degree-5 fits by 0.8 % of their peak. More than this fraction is refused.
inline constexpr double kPsiNegativeFraction = 0.05;
// Grid on which the flow polynomials are checked over [exhaust, supply].
inline constexpr int kFlowCheckPoints = 1001;
// Inputs: up to 1 kV, as the gains' u_max_V.
inline constexpr double kMaxVoltageV = 1000.0;
// Motion: 100 m/s and 1e5 m/s^2 are far beyond any pneumatic carriage (0.6 m/s in the paper).
inline constexpr double kMaxVelocityMS = 100.0;
inline constexpr double kMaxAccelerationMS2 = 1.0e5;
// Time: one log or trajectory lasts at most a day (a trace at 4 ms of 21.6 million samples).
inline constexpr double kMaxTimeS = 86400.0;
// Trajectories: a segment of at least 1 ms (a move faster than that is a step the law cannot
// follow: its jerk grows as 1 / T^3), at most an hour in all, at most 10 000 segments.
inline constexpr double kMinSegmentS = 1.0e-3;
inline constexpr double kMaxTrajectoryS = 3600.0;
inline constexpr std::size_t kMaxSegments = 10000;
// Sample times: 0.1 ms to 1 s (as the gains).
inline constexpr double kMinSampleTimeS = 1.0e-4, kMaxSampleTimeS = 1.0;
// A log's sample time: loggers may sample faster than the loop, down to 10 us.
inline constexpr double kMinLogSampleTimeS = 1.0e-5;

}  // namespace pneumo::model::limits
