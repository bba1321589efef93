// Issue 17 item 3: `dribble animate` writes a GIF of at least 50 frames of a
// simulation, whose first frame shows the ball at its initial height
// (asserted on the frame data and on the pixels of the first frame), and
// whose finger bends in some frame (the contact is shown); in 6-DoF closed
// loop a top view beside it with the study's set-point; an MP4 through
// ffmpeg (that test is built only where CMake found ffmpeg and ffprobe).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/exit_codes.h"
#include "cli/python_runner.h"
#include "tests/run_dribble.h"
#include "tolerances.h"

namespace dribble {
namespace {

using testing::kRoundOff;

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
    } else if (kind == 0x2C) {  // image descriptor
      const std::uint8_t flags = byte(at + 8);
      at += 9;
      if (flags & 0x80) at += 3u << ((flags & 7) + 1);  // local colour table
      ++at;                                             // LZW minimum code size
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
  // The same double in both files ("%.17g" in the CSV, nlohmann's round-trip
  // dump in the JSON): equal; kRoundOff is looser than the round trip needs.
  EXPECT_NEAR(z0, summary["cycles"][0]["ball_height_start"].get<double>(), kRoundOff);
  // The finger bends while the ball presses on it, in some frame.
  double deepest = 0.0;
  for (const json& f : meta["frame_data"])
    deepest = std::max(deepest, f["tip_deflection_m"].get<double>());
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
  EXPECT_EQ(meta["views"], json::array({"side"})) << "a 1-DoF ball never moves sideways";
}

// The pixels (R G B per line) of frame 0 of `gif` at the given points.
std::vector<std::vector<int>> FirstFramePixels(const std::string& gif,
                                               const std::vector<std::pair<int, int>>& points) {
  std::string probe =
      "import sys\nfrom PIL import Image\nim = Image.open(sys.argv[1]); im.seek(0)\n"
      "rgb = im.convert('RGB')\nfor i in range(2, len(sys.argv), 2):\n"
      "    print(*rgb.getpixel((int(sys.argv[i]), int(sys.argv[i + 1]))))\n";
  std::vector<std::string> argv = {PythonInterpreter(), "-c", probe, gif};
  for (const auto& [x, y] : points) {
    argv.push_back(std::to_string(x));
    argv.push_back(std::to_string(y));
  }
  std::ostringstream out, err;
  const ProcessResult probed = RunProcess(argv, out, err);
  EXPECT_TRUE(probed.exited() && probed.exit_code == 0) << err.str();
  std::istringstream in(out.str());
  std::vector<std::vector<int>> pixels;
  int r = 0, g = 0, b = 0;
  while (in >> r >> g >> b) pixels.push_back({r, g, b});
  return pixels;
}

// tab:orange (255 127 14) after the GIF's palette and antialiasing.
bool Orange(const std::vector<int>& p) {
  return p[0] > 200 && p[1] > 90 && p[1] < 170 && p[2] < 70;
}

std::vector<std::string> CsvFields(const std::string& line) {
  std::vector<std::string> fields;
  std::istringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  return fields;
}

TEST(Animate, SixDofClosedLoopHasATopViewWithTheStudysSetPoint) {
  const std::string dir = testing::FreshTempDir("animate_6dof");
  const std::string study = testing::SourceDir() + "/studies/paper_6dof_closed_loop.json";
  testing::DribbleRun run = RunDribble({"simulate", study, "--cycles", "1", "--out", dir});
  ASSERT_EQ(run.exit_code, kExitSuccess) << run.err;
  run = RunDribble({"animate", dir, "--frames", "50", "--study", study});
  ASSERT_EQ(run.exit_code, kExitSuccess) << run.err;
  const std::string gif = dir + "/animation.gif";
  EXPECT_EQ(GifFrames(ReadWholeFile(gif)), 50);
  const json meta = json::parse(ReadWholeFile(dir + "/animation.frames.json"));
  EXPECT_EQ(meta["views"], json::array({"side", "top"}));
  // The study's model.controller.setpoint.
  const json setpoint = json::parse(ReadWholeFile(study))["model"]["controller"]["setpoint"];
  EXPECT_EQ(meta["setpoint_m"], setpoint);
  // The first frame's ball is the first sample's (3 cm, 4 cm off the set-point).
  const std::vector<std::string> first =
      CsvFields(FirstDataLine(ReadWholeFile(dir + "/trajectory.csv")));
  const std::vector<std::string> header =
      CsvFields(ReadWholeFile(dir + "/trajectory.csv")
                    .substr(0, ReadWholeFile(dir + "/trajectory.csv").find('\n')));
  const auto column = [&](const std::string& name) {
    const auto at = std::find(header.begin(), header.end(), name);
    EXPECT_NE(at, header.end()) << name;
    return std::stod(first.at(static_cast<std::size_t>(at - header.begin())));
  };
  const json& frame0 = meta["frame_data"][0];
  EXPECT_DOUBLE_EQ(frame0["ball_x_m"].get<double>(), column("ball_x_m"));
  EXPECT_DOUBLE_EQ(frame0["ball_y_m"].get<double>(), column("ball_y_m"));
  EXPECT_GT(std::hypot(column("ball_x_m") - setpoint[0].get<double>(),
                       column("ball_y_m") - setpoint[1].get<double>()),
            0.04);
  // The top view draws the ball's outline: orange on the circle of its
  // radius (within the 2-pixel line, so one of five pixels across it), white
  // half-way between the centre and the outline on the side away from the
  // finger, which lies along +y at the hand's x.
  const std::vector<double> c = frame0["ball_top_px"].get<std::vector<double>>();
  const double r = frame0["ball_top_radius_px"].get<double>();
  ASSERT_GT(r, 10.0);
  std::vector<std::pair<int, int>> points;
  const int cy = static_cast<int>(std::lround(c[1]));
  for (int dx = -2; dx <= 2; ++dx)
    points.push_back({static_cast<int>(std::lround(c[0] + r)) + dx, cy});
  points.push_back({static_cast<int>(std::lround(c[0] + r / 2)), cy});
  const std::vector<std::vector<int>> pixels = FirstFramePixels(gif, points);
  ASSERT_EQ(pixels.size(), points.size());
  EXPECT_TRUE(std::any_of(pixels.begin(), pixels.begin() + 5, Orange)) << "no outline at radius";
  EXPECT_FALSE(Orange(pixels[5])) << "the top view's ball is filled";
}

TEST(Animate, AStudyOtherThanTheSimulatedOneIsBadInput) {
  const std::string dir = testing::FreshTempDir("animate_other_study");
  testing::DribbleRun run =
      RunDribble({"simulate", testing::DefaultStudyPath(), "--cycles", "1", "--out", dir});
  ASSERT_EQ(run.exit_code, kExitSuccess) << run.err;
  const std::string other = testing::SourceDir() + "/studies/paper_6dof.json";
  run = RunDribble({"animate", dir, "--study", other});
  EXPECT_EQ(run.exit_code, kExitBadInput);
  EXPECT_NE(run.err.find("is not the one simulated"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir + "/animation.gif"));
}

TEST(Animate, AnOtherExtensionIsBadInputAndAnMp4WithoutFfmpegFailsNamingIt) {
  const std::string dir = testing::FreshTempDir("animate_formats");
  testing::DribbleRun run =
      RunDribble({"simulate", testing::DefaultStudyPath(), "--cycles", "1", "--out", dir});
  ASSERT_EQ(run.exit_code, kExitSuccess) << run.err;
  run = RunDribble({"animate", dir, "--out", dir + "/a.avi"});
  EXPECT_EQ(run.exit_code, kExitBadInput);
  EXPECT_NE(run.err.find("must end in .gif or .mp4"), std::string::npos) << run.err;
  // A PATH with no ffmpeg on it (the test's own PATH is restored after).
  const char* saved = std::getenv("PATH");
  const std::string path = saved == nullptr ? "" : saved;
  const std::string empty = testing::FreshTempDir("animate_no_ffmpeg_path");
  ::setenv("PATH", empty.c_str(), 1);
  run = RunDribble({"animate", dir, "--out", dir + "/a.mp4"});
  ::setenv("PATH", path.c_str(), 1);
  EXPECT_EQ(run.exit_code, kExitComputationFailed);
  EXPECT_NE(run.err.find("an MP4 needs ffmpeg on PATH"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir + "/a.mp4"));
}

#ifdef DRIBBLE_FFPROBE
// Built only where CMake found ffmpeg and ffprobe (tests/CMakeLists.txt).
TEST(Animate, Mp4HasTheFramesAsked) {
  const std::string dir = testing::FreshTempDir("animate_mp4");
  testing::DribbleRun run =
      RunDribble({"simulate", testing::DefaultStudyPath(), "--cycles", "2", "--out", dir});
  ASSERT_EQ(run.exit_code, kExitSuccess) << run.err;
  const std::string mp4 = dir + "/animation.mp4";
  run = RunDribble({"animate", dir, "--frames", "50", "--out", mp4});
  ASSERT_EQ(run.exit_code, kExitSuccess) << run.err;
  std::ostringstream out, err;
  const ProcessResult probed = RunProcess(
      {DRIBBLE_FFPROBE, "-v", "error", "-count_frames", "-select_streams", "v:0", "-show_entries",
       "stream=codec_name,width,height,nb_read_frames", "-of", "json", mp4},
      out, err);
  ASSERT_TRUE(probed.exited() && probed.exit_code == 0) << err.str();
  const json stream = json::parse(out.str())["streams"][0];
  EXPECT_EQ(stream["codec_name"], "h264");
  EXPECT_EQ(std::stol(stream["nb_read_frames"].get<std::string>()), 50);
  // One view of 5 x 6 in at 80 dpi (cli/plot/dribble_animate.py VIEW_SIZE, FRAME_DPI).
  EXPECT_EQ(stream["width"], 400);
  EXPECT_EQ(stream["height"], 480);
  const json meta = json::parse(ReadWholeFile(dir + "/animation.frames.json"));
  EXPECT_EQ(meta["format"], "mp4");
  EXPECT_EQ(meta["frames"], 50);
}
#endif

TEST(Animate, AFolderWithoutTrajectoryIsBadInputNamingThePath) {
  const std::string dir = testing::FreshTempDir("animate_empty");
  const testing::DribbleRun run = RunDribble({"animate", dir});
  EXPECT_EQ(run.exit_code, kExitBadInput);
  EXPECT_NE(run.err.find(dir + "/trajectory.csv: no such file"), std::string::npos) << run.err;
  EXPECT_FALSE(fs::exists(dir + "/animation.gif"));
}

}  // namespace
}  // namespace dribble
