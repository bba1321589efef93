// Issue 17 item 3: `dribble animate` writes a GIF of at least 50 frames of a
// simulation, whose first frame shows the ball at its initial height
// (asserted on the frame data and on the pixels of the first frame), and
// whose finger bends in some frame (the contact is shown).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/python_runner.h"
#include "tests/run_dribble.h"

namespace dribble {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;
using testing::ReadWholeFile;
using testing::RunDribble;

// The number of images in a GIF, by walking its blocks (GIF89a spec).
long GifFrames(const std::string& gif) {
  const auto byte = [&](std::size_t i) { return static_cast<std::uint8_t>(gif.at(i)); };
  if (gif.size() < 13 || gif.compare(0, 3, "GIF") != 0) return -1;
  std::size_t at = 13;
  if (byte(10) & 0x80) at += 3u << ((byte(10) & 7) + 1);  // global colour table
  const auto skip_sub_blocks = [&] {
    while (byte(at) != 0) at += byte(at) + 1u;
    ++at;
  };
  long frames = 0;
  for (;;) {
    const std::uint8_t kind = byte(at++);
    if (kind == 0x3B) return frames;  // trailer
    if (kind == 0x21) {               // extension: label, sub-blocks
      ++at;
      skip_sub_blocks();
    } else if (kind == 0x2C) {        // image descriptor
      const std::uint8_t flags = byte(at + 8);
      at += 9;
      if (flags & 0x80) at += 3u << ((flags & 7) + 1);  // local colour table
      ++at;                                              // LZW minimum code size
      skip_sub_blocks();
      ++frames;
    } else {
      return -1;
    }
  }
}

std::string FirstDataLine(const std::string& csv) {
  std::istringstream in(csv);
  std::string line;
  std::getline(in, line);  // header
  std::getline(in, line);
  return line;
}

TEST(Animate, GifHasFiftyFramesAndTheFirstShowsTheBallAtItsInitialHeight) {
  const std::string dir = testing::FreshTempDir("animate_default");
  testing::DribbleRun run =
      RunDribble({"simulate", testing::DefaultStudyPath(), "--cycles", "2", "--out", dir});
  ASSERT_EQ(run.exit_code, kExitSuccess) << run.err;
  run = RunDribble({"animate", dir, "--frames", "50"});
  if (run.exit_code == kExitComputationFailed &&
      run.err.find("cannot import") != std::string::npos) {
    GTEST_SKIP() << run.err;
  }
  ASSERT_EQ(run.exit_code, kExitSuccess) << run.err;
  const std::string gif = dir + "/animation.gif";
  EXPECT_EQ(GifFrames(ReadWholeFile(gif)), 50);

  const json meta = json::parse(ReadWholeFile(dir + "/animation.frames.json"));
  ASSERT_EQ(meta["frames"], 50);
  ASSERT_EQ(meta["frame_data"].size(), 50u);
  // The initial height: the trajectory's first sample (ball_z_m is column 6).
  std::istringstream first(FirstDataLine(ReadWholeFile(dir + "/trajectory.csv")));
  std::string field;
  for (int i = 0; i < 6; ++i) std::getline(first, field, ',');
  const double z0 = std::stod(field);
  const json& frame0 = meta["frame_data"][0];
  EXPECT_DOUBLE_EQ(frame0["t"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(frame0["ball_z_m"].get<double>(), z0);
  const json summary = json::parse(ReadWholeFile(dir + "/summary.json"));
  EXPECT_NEAR(z0, summary["cycles"][0]["ball_height_start"].get<double>(), 1e-12);
  // The finger bends while the ball presses on it, in some frame.
  double deepest = 0.0;
  for (const json& f : meta["frame_data"]) deepest = std::max(deepest, f["tip_deflection_m"].get<double>());
  EXPECT_GT(deepest, 1e-3);

  // The pixel at the ball's centre in the first frame is the ball's orange
  // (tab:orange, 255 127 14), and 1.5 radii above it is not.
  const std::vector<double> px = frame0["ball_px"].get<std::vector<double>>();
  const std::string probe =
      "import sys\nfrom PIL import Image\nim = Image.open(sys.argv[1]); im.seek(0)\n"
      "rgb = im.convert('RGB')\nx, y = int(float(sys.argv[2])), int(float(sys.argv[3]))\n"
      "print(*rgb.getpixel((x, y)))\nprint(*rgb.getpixel((x, max(0, y - int(sys.argv[4])))))\n";
  const double radius_px = frame0["ball_radius_px"].get<double>();
  ASSERT_GT(radius_px, 5.0);
  std::ostringstream out, err;
  const ProcessResult probed =
      RunProcess({PythonInterpreter(), "-c", probe, gif, std::to_string(px[0]),
                  std::to_string(px[1]), std::to_string(static_cast<int>(1.5 * radius_px))},
                 out, err);
  ASSERT_TRUE(probed.exited() && probed.exit_code == 0) << err.str();
  std::istringstream colours(out.str());
  int r = 0, g = 0, b = 0, r2 = 0, g2 = 0, b2 = 0;
  colours >> r >> g >> b >> r2 >> g2 >> b2;
  EXPECT_GT(r, 200) << r << " " << g << " " << b;
  EXPECT_GT(g, 90);
  EXPECT_LT(g, 170);
  EXPECT_LT(b, 70);
  EXPECT_FALSE(r2 > 200 && g2 > 90 && g2 < 170 && b2 < 70) << "above the ball is orange too";
}

TEST(Animate, AFolderWithoutTrajectoryIsBadInputNamingThePath) {
  const std::string dir = testing::FreshTempDir("animate_empty");
  const testing::DribbleRun run = RunDribble({"animate", dir});
  EXPECT_EQ(run.exit_code, kExitBadInput);
  EXPECT_NE(run.err.find(dir + "/trajectory.csv: no such file"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir + "/animation.gif"));
}

}  // namespace
}  // namespace dribble
