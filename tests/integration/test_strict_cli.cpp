// Issue 15 items 4 and 5 on the command line: option values that used to
// wrap, be replaced by a default or reach the run are usage errors (exit 2,
// one line "<program>: --option: ..."), in tissueq and tissueq-drive-emu;
// endless files fail at once; a truncated video is reported, with no
// OpenCV/GStreamer line before ours.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Outcome {
  int code = -1;
  std::string err;
  double seconds = 0;
};

// One folder per run, removed at exit.
struct Workdir {
  Workdir() : path(fs::temp_directory_path() / ("tq-strict-" + std::to_string(::getpid()))) {
    fs::create_directories(path);
  }
  ~Workdir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path path;
};
const fs::path& workdir() {
  static const Workdir d;
  return d.path;
}

Outcome run(const std::string& bin, const std::string& args) {
  const std::string err = (workdir() / "stderr").string();
  const auto t0 = std::chrono::steady_clock::now();
  const int rc = std::system((bin + " " + args + " >/dev/null 2>" + err).c_str());
  Outcome o;
  o.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  o.code = WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  o.err = ss.str();
  return o;
}
Outcome tissueq(const std::string& args) {
  return run(TISSUEQ_BIN, args);
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

const std::string kScene = std::string(TISSUEQ_SOURCE_DIR) + "/scenes/c1.yaml";

// `args` is refused before anything runs: exit 2, one line naming `option`.
void expect_usage_error(const std::string& program, const Outcome& o, const std::string& option,
                        const std::string& args) {
  EXPECT_EQ(o.code, 2) << args << ": " << o.err;
  EXPECT_EQ(lines(o.err), 1) << args << ": " << o.err;
  EXPECT_EQ(o.err.rfind(program + ": " + option + ": ", 0), 0u) << args << ": " << o.err;
}

TEST(StrictCli, TrainOptionsAreRefusedNotWrappedOrDefaulted) {
  const std::string base = "train --scene " + kScene + " --out " + (workdir() / "t").string();
  for (const auto& [extra, option] : std::initializer_list<std::pair<const char*, const char*>>{
           {"--seed -1", "--seed"},
           {"--seed 99999999999999999999", "--seed"},
           {"--seed 9223372036854775808", "--seed"},
           {"--episodes 0", "--episodes"},
           {"--actions 0", "--actions"},
           {"--error-scale nan", "--error-scale"},
           {"--max-stretch-mm 0", "--max-stretch-mm"},
           {"--lr-gain inf", "--lr-gain"},
           {"--min-area-fraction 7", "--min-area-fraction"},
           {"--nlms 2", "--nlms"}}) {
    const std::string args = base + " " + extra;
    expect_usage_error("tissueq", tissueq(args), option, args);
  }
  EXPECT_FALSE(fs::exists(workdir() / "t"));
}

TEST(StrictCli, RunSecondsAndBenchRateAreCheckedFirst) {
  const std::string run = "run --config " + std::string(TISSUEQ_SOURCE_DIR) +
                          "/configs/sim-c1.yaml --out " + (workdir() / "r").string();
  for (const char* s : {"nan", "-1", "0", "inf"})
    expect_usage_error("tissueq", tissueq(run + " --seconds " + s), "--seconds", s);
  const Outcome hz = tissueq("bench loop --hz nan --seconds 1 --rounds 1");
  expect_usage_error("tissueq", hz, "--hz", "--hz nan");
  EXPECT_EQ(hz.err.find("SCHED_FIFO"), std::string::npos) << hz.err;
  // The background and the trace's options, before anything is built or run.
  const Outcome bg = tissueq("bench loop --background bogus --seconds 1 --rounds 1");
  expect_usage_error("tissueq", bg, "--background", "--background bogus");
  const Outcome trace = tissueq("bench loop --trace 5 --seconds 1 --rounds 1");
  expect_usage_error("tissueq", trace, "--trace", "--trace without --trace-out");
  const Outcome many = tissueq("bench loop --trace 100000 --trace-out x.json --seconds 1");
  expect_usage_error("tissueq", many, "--trace", "--trace 100000");
  const Outcome can = tissueq("bench can --in-process --background bogus");
  expect_usage_error("tissueq", can, "--background", "bench can --background bogus");
  // The socket mode runs loaded too; a missing interface fails at once, before
  // the background is built.
  const Outcome socket = tissueq("bench can --background all --cycles 10 --iface tqnone0");
  EXPECT_EQ(socket.code, 1) << socket.err;
  EXPECT_NE(socket.err.find("--iface tqnone0: "), std::string::npos) << socket.err;
  EXPECT_LT(socket.seconds, 10.0);
  const Outcome hb = tissueq("bench can --background none --heartbeat-timeout-ms 10");
  expect_usage_error("tissueq", hb, "--heartbeat-timeout-ms", "--heartbeat-timeout-ms 10");
}

TEST(StrictCli, EndlessInputFilesFailAtOnce) {
  const Outcome scene = tissueq("train --scene /dev/zero --out " + (workdir() / "z").string());
  EXPECT_EQ(scene.code, 1) << scene.err;
  EXPECT_EQ(scene.err, "tissueq: /dev/zero:0: (file): larger than the 4 MiB cap\n");
  EXPECT_LT(scene.seconds, 10.0);
  const Outcome policy =
      tissueq("test --scene " + kScene + " --policy /dev/zero --out " + (workdir() / "z").string());
  EXPECT_EQ(policy.code, 1) << policy.err;
  EXPECT_EQ(policy.err, "tissueq: /dev/zero: larger than the 4 MiB cap\n");
  EXPECT_LT(policy.seconds, 10.0);
  std::printf("/dev/zero refused in %.3f s (scene), %.3f s (policy)\n", scene.seconds,
              policy.seconds);
}

TEST(StrictCli, DriveEmulatorUsageErrorsExit2WithItsName) {
  for (const auto& [args, option] : std::initializer_list<std::pair<const char*, const char*>>{
           {"--iface vcan0 --nodes 1,1", "--nodes"},
           {"--iface vcan0 --seconds nan", "--seconds"},
           {"--iface vcan0 --seconds -1", "--seconds"},
           {"--iface vcan0 --heartbeat-ms -1", "--heartbeat-ms"},
           {"--iface vcan0 --max-speed 0", "--max-speed"}})
    expect_usage_error("tissueq-drive-emu", run(TISSUEQ_DRIVE_EMU, args), option, args);
  // CLI11's own errors (104 missing, 106 bad value once) are exit 2 with the name.
  for (const char* args : {"", "--iface vcan0 --bogus", "--iface vcan0 --max-speed x"}) {
    const Outcome o = run(TISSUEQ_DRIVE_EMU, args);
    EXPECT_EQ(o.code, 2) << args << ": " << o.err;
    EXPECT_EQ(lines(o.err), 1) << args << ": " << o.err;
    EXPECT_EQ(o.err.rfind("tissueq-drive-emu: ", 0), 0u) << args << ": " << o.err;
  }
  EXPECT_EQ(run(TISSUEQ_DRIVE_EMU, "--help").code, 0);
}

TEST(StrictCli, BadAndTruncatedVideosAreOneLineOfOurs) {
  const fs::path junk = workdir() / "junk.avi";
  {
    std::ofstream out(junk, std::ios::binary);
    for (int i = 0; i < 5000; ++i) out.put(static_cast<char>((i * 7919) & 0xff));
  }
  const Outcome bad =
      tissueq("track --input " + junk.string() + " --out " + (workdir() / "b").string());
  EXPECT_EQ(bad.code, 1);
  EXPECT_EQ(bad.err, "tissueq: " + junk.string() + ": cannot open the video file\n");

  const fs::path cut = workdir() / "cut.avi";
  {
    cv::VideoWriter w(cut.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 25.0,
                      cv::Size(64, 48));
    ASSERT_TRUE(w.isOpened());
    cv::Mat noise(48, 64, CV_8UC3);
    for (int k = 0; k < 60; ++k) {
      cv::randu(noise, 0, 255);
      w.write(noise);
    }
  }
  fs::resize_file(cut, fs::file_size(cut) / 2);
  const Outcome t = tissueq("track --input " + cut.string() + " --no-overlay --out " +
                            (workdir() / "c").string());
  EXPECT_EQ(t.code, 1) << t.err;
  EXPECT_EQ(lines(t.err), 1) << t.err;
  EXPECT_NE(t.err.find("truncated: the file ended after "), std::string::npos) << t.err;
  EXPECT_NE(t.err.find(" of the 60 frames its container declares"), std::string::npos) << t.err;
  std::ifstream summary(workdir() / "c" / "summary.json");
  std::stringstream ss;
  ss << summary.rdbuf();
  EXPECT_NE(ss.str().find("\"ended\": \"truncated"), std::string::npos) << ss.str();
}

// OpenCV's image-file and video libraries (and the ~215 objects they pull in)
// are not loaded when the program starts: only the media module loads them,
// on first use (hal/video/media.hpp).
TEST(StrictCli, StartsWithoutOpenCvsCodecLibraries) {
  const std::string list = (workdir() / "loaded").string();
  const int rc = std::system(
      ("LD_TRACE_LOADED_OBJECTS=1 " + std::string(TISSUEQ_BIN) + " >" + list + " 2>&1").c_str());
  ASSERT_EQ(WIFEXITED(rc) ? WEXITSTATUS(rc) : -1, 0);
  std::ifstream in(list);
  std::stringstream ss;
  ss << in.rdbuf();
  ASSERT_NE(ss.str().find("libopencv_core"), std::string::npos) << ss.str();  // the list is real
  EXPECT_EQ(ss.str().find("libopencv_imgcodecs"), std::string::npos) << ss.str();
  EXPECT_EQ(ss.str().find("libopencv_videoio"), std::string::npos) << ss.str();
  EXPECT_LT(lines(ss.str()), 80) << ss.str();
}

// A media module that cannot be loaded is one line naming it and why, from
// the commands that need it (reading videos and image folders, writing the
// test episode's video). Training and rendering never load it: their PNGs
// are libpng's (apps/png.hpp), so they run whole without it.
TEST(StrictCli, MissingMediaModuleIsOneLineNamingIt) {
  const std::string missing = "TISSUEQ_MEDIA_MODULE=/nonexistent/libtissueq_media.so ";
  const fs::path frames = workdir() / "frames";
  fs::create_directories(frames);
  std::ofstream(frames / "frame_1.png") << "not read: the module is missing";
  const Outcome r = run(missing + TISSUEQ_BIN, "track --input " + frames.string() + " --out " +
                                                   (workdir() / "tr").string());
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(
      r.err.find(frames.string() + ": cannot load the image/video module "
                                   "(TISSUEQ_MEDIA_MODULE): /nonexistent/libtissueq_media.so: "
                                   "cannot open shared object file"),
      std::string::npos)
      << r.err;

  // A shared object that is not the module: refused by its missing entry point.
  const Outcome other =
      run("TISSUEQ_MEDIA_MODULE=libm.so.6 " + std::string(TISSUEQ_BIN),
          "track --input " + frames.string() + " --out " + (workdir() / "tr2").string());
  EXPECT_EQ(other.code, 1) << other.err;
  EXPECT_NE(other.err.find("libm.so.6: no tissueq_media_v1 in it"), std::string::npos) << other.err;

  const fs::path out = workdir() / "t-media";
  const Outcome t =
      run(missing + TISSUEQ_BIN,
          "train --scene " + kScene + " --episodes 1 --actions 20 --quiet --out " + out.string());
  EXPECT_EQ(t.code, 0) << t.err;
  EXPECT_TRUE(fs::exists(out / "policy.json")) << t.err;
  EXPECT_GT(fs::file_size(out / "reward.png"), 1000u) << t.err;
  const fs::path png = workdir() / "m.png";
  const Outcome rr =
      run(missing + TISSUEQ_BIN, "render --scene " + kScene + " --out " + png.string());
  EXPECT_EQ(rr.code, 0) << rr.err;
  EXPECT_GT(fs::file_size(png), 1000u) << rr.err;
}

}  // namespace
