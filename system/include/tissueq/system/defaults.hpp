#pragma once
// The method's tuned defaults: every value the closed loop (`tissueq train`,
// `test`, `baseline`, `sweep`, `run`) uses where the paper leaves a choice
// open, with the docs/reproduction.md section holding the measurement that
// chose it. SessionTuning (scene_setup.hpp) overrides them for experiments;
// the learner and tracker libraries keep their own, generic, defaults.
namespace tissueq::system::defaults {

// Features f1..f16 use e / s. The TTPs move 2-3 px per 1 mm action and start
// 20-65 px from their IDPs: at the toy plant's 200 px the random starting
// weights still dominated after 2000 actions; 35 and 20 diverged.
// reproduction.md, "What was wrong, and what changed", item 1 (c1 seeds 1-4: 1/4 -> 3/4).
inline constexpr double kErrorScalePx = 50.0;

// The TD step divided by max(1, |f|^2): the LMS step is stable only while
// alpha |f|^2 < 2, and exploration drives |e| to 100 px.
// reproduction.md, "What was wrong, and what changed", item 2 (c3: 2/2 diverged -> 2/2 solved).
inline constexpr bool kNormalizedStep = true;

// K of the learning rate's K / (K + n): 1000 makes the rate fall to a third
// of its start over the 2000 actions; a high rate lets the positive TD
// targets pile credit onto whichever grasper greedy moved.
// reproduction.md, "Session 3", "Learning-rate K" (seeds 1-20: K 1000 79/80, 500 77/80, 3000
// 73/80).
inline constexpr double kLearningRateK = 1000.0;

// w17 (the stop feature) starts at success_reward / (1 - gamma) instead of
// its U[-0.5, 0.5] draw, which was never trained in the failing runs.
// reproduction.md, "Session 2: the stop feature's weight" (c4: 10/20 -> 15/20).
inline constexpr bool kStopPrior = true;

// Moves the safety limits would refuse are neither chosen nor valued.
// reproduction.md, "Session 3", "Move mask" (c4: 10/20 -> 16/20).
inline constexpr bool kMaskRefusedMoves = true;

// Undo a move after which a TTP was hidden: measured worse, kept off.
// reproduction.md, "What was wrong, and what changed", item 4 (c1 seeds 1-4: 3/4 -> 1/4),
// and "Tried in session 2, measured worse, not kept".
inline constexpr bool kRetreatOnOcclusion = false;

// Safety: each grasper at most this far from its rest point (a cap on tissue
// strain), inside the scene's workspace box; c2 and c3's goals need 15.2 mm,
// a 12 mm cap did not rescue the failing seeds.
// reproduction.md, "What was wrong, and what changed" (after item 4), and
// "Choices the paper left open", safety.
inline constexpr double kMaxStretchM = 0.016;

// No fresh observation this long after the controller asked: safe stop.
// reproduction.md, "Choices the paper left open", safety (stale watchdog 1 s).
inline constexpr double kObservationTimeoutS = 1.0;

// The supervisor's per-cycle step limit: this many times the shaper's
// largest step (max speed x period), room for its rounding and the first
// cycle of a move. Not a tuned value (the supervisor's bound, not a policy).
inline constexpr double kStepLimitOverShaper = 1.5;

// The TTP tracker's validity thresholds (least visible area of a TTP's blob,
// least roundness): the camera's oblique view images a far TTP at half the
// area and less round; the tracker's own 0.75 / 0.8 flagged it hidden in
// 1984 of 2010 views of c2 seed 1. A half-covered disc's centroid is off by
// at most 0.42 r (about 2 px).
// reproduction.md, "What was wrong, and what changed", item 3 (sweep 4 x 5:
// c2 0/5 -> 5/5, c4 0/5 -> 3/5), and "Tried in session 2" (0.45 kept).
inline constexpr double kMinAreaFraction = 0.45;
inline constexpr double kMinFillFraction = 0.5;

}  // namespace tissueq::system::defaults
