// System (system.hpp): a sim run stopped before it starts, one stopped by its
// seconds budget, the order of the parts' errors, and what a run builds.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

#include "tissueq/system/run_config.hpp"
#include "tissueq/system/system.hpp"

namespace tissueq::system {
namespace {

RunConfig config(const std::string& arm_and_camera) {
  const std::string text = "scene: " + std::string(TISSUEQ_SOURCE_DIR) + "/scenes/c1.yaml\n" +
                           arm_and_camera +
                           "policy: { mode: train, episodes: 1, actions: 3 }\n"
                           "realtime: { lock_memory: false, priority: 0 }\n";
  return parse_run_config(text, "/tmp/test_system.yaml");
}

struct Seen final : SystemObserver {
  void started(double, std::int64_t period_ns) override { period = period_ns; }
  void stopped() override { ++stops; }
  std::int64_t period = 0;
  int stops = 0;
};

TEST(System, SimRunStoppedBeforeItStartsShutsDownCleanly) {
  System sys(config("arm: { backend: sim }\ncamera: { backend: sim }\n"), {});
  EXPECT_TRUE(sys.has_plant());
  EXPECT_TRUE(sys.renders());
  EXPECT_TRUE(sys.train());
  EXPECT_EQ(sys.period_ns(), 1'000'000);  // the plant's step
  EXPECT_EQ(sys.decision_budget(), 3u);
  sys.request_stop();  // as a signal during the arm's start-up would
  Seen seen;
  const RunResult& r = sys.run(&seen);
  EXPECT_EQ(seen.period, 1'000'000);
  EXPECT_EQ(seen.stops, 1);
  EXPECT_TRUE(r.ran.is_ok());
  EXPECT_TRUE(r.interrupted);
  EXPECT_TRUE(r.partial());
  EXPECT_FALSE(r.fail_safe());
  EXPECT_FALSE(r.policy_complete());
  EXPECT_TRUE(r.shutdown_ok);
  EXPECT_TRUE(r.has_plant);
  EXPECT_EQ(r.image_width, 640);
  EXPECT_THROW(sys.run(), std::runtime_error);  // once only
}

TEST(System, SecondsBudgetEndsTheRun) {
  SystemOptions o;
  o.seconds = 0.2;
  RunConfig c = config("arm: { backend: sim }\ncamera: { backend: sim }\n");
  c.policy.actions = 100000;  // far more than 0.2 s allows
  System sys(c, o);
  const RunResult& r = sys.run();
  EXPECT_TRUE(r.budget_expired);
  EXPECT_FALSE(r.interrupted);
  EXPECT_TRUE(r.partial());
  EXPECT_TRUE(r.shutdown_ok);
  EXPECT_GE(r.run_s, 0.2);
  EXPECT_LT(r.run_s, 5.0);
}

TEST(System, ErrorsNameTheFieldAtFault) {
  // A CAN arm and a real camera: the camera is opened first (no plant, no
  // renderer is built for it), and a missing device is one line.
  const std::string can =
      "arm:\n  backend: can\n  iface: tqnone0\n  axes: [{node: 1}, {node: 2}, {node: 3}, "
      "{node: 4}]\n";
  try {
    System sys(config(can + "camera: { backend: v4l2, device: /dev/tq-none, initial_ttp_px: "
                            "[[300, 200], [340, 260]] }\n"),
               {});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "/tmp/test_system.yaml: camera.device: /dev/tq-none: cannot be opened");
  }
  // An images folder that is not there.
  try {
    System sys(config(can + "camera: { backend: images, path: /tmp/tq-none, initial_ttp_px: "
                            "[[300, 200], [340, 260]] }\n"),
               {});
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("/tmp/test_system.yaml: camera.path: ", 0), 0u)
        << e.what();
  }
  // Greedy needs a policy.
  RunConfig g = config("arm: { backend: sim }\ncamera: { backend: sim }\n");
  g.policy.mode = PolicyMode::kGreedy;
  EXPECT_THROW(System(g, {}), std::runtime_error);
}

}  // namespace
}  // namespace tissueq::system
