#pragma once
/// `dribble animate RESULT_DIR [--out FILE] [--frames N] [--study STUDY]`: a GIF (or MP4) of a
/// simulation's trajectory.csv (what `dribble simulate --out DIR` writes),
/// drawn by cli/plot/dribble_animate.py with matplotlib and Pillow (Debian
/// python3-matplotlib, python3-pil), run without a shell. A side view of the
/// floor, the ball, the hand and the finger bending by its cantilever shape,
/// the finger force as an arrow, the time and the contact state, and in 3-
/// and 6-DoF a top view (ball, finger footprint, set-point); beside the
/// GIF, FILE's stem + ".frames.json" holds each frame's data (docs/plots.md).
#include <ostream>
#include <string>

namespace dribble {

struct AnimateOptions {
  std::string input;     ///< a result folder with trajectory.csv, or the CSV itself
  std::string out_file;  ///< "" = <folder>/animation.gif
  int frames = 90;       ///< at least 50
  /// The study simulated ("" = none): the finger's length and width and, in
  /// closed loop, the set-point for the top view; checked against
  /// summary.json's study_hash.
  std::string study_path;
};

/// `out_file` ending in .gif gives a GIF (Pillow), in .mp4 an MP4 through
/// ffmpeg, which must be on PATH (dribble does not depend on it).
/// Exit codes: 0 written, 1 Python, matplotlib or Pillow missing, ffmpeg
/// missing for an MP4, or the animation failed, 2 bad input (no
/// trajectory.csv, a malformed one, another extension, a study that is not
/// valid or not the one simulated).
int RunAnimate(const AnimateOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dribble
