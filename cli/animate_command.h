#pragma once
/// `dribble animate RESULT_DIR [--out FILE] [--frames N]`: a GIF of a
/// simulation's trajectory.csv (what `dribble simulate --out DIR` writes),
/// drawn by cli/plot/dribble_animate.py with matplotlib and Pillow (Debian
/// python3-matplotlib, python3-pil), run without a shell. A side view of the
/// floor, the ball, the hand and the finger bending by its cantilever shape,
/// the finger force as an arrow, the time and the contact state; beside the
/// GIF, FILE's stem + ".frames.json" holds each frame's data (docs/plots.md).
#include <ostream>
#include <string>

namespace dribble {

struct AnimateOptions {
  std::string input;     ///< a result folder with trajectory.csv, or the CSV itself
  std::string out_file;  ///< "" = <folder>/animation.gif
  int frames = 90;       ///< at least 50
};

/// Exit codes: 0 written, 1 Python, matplotlib or Pillow missing or the
/// animation failed, 2 bad input (no trajectory.csv, a malformed one).
int RunAnimate(const AnimateOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dribble
