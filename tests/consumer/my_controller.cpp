// Your own control law in reemvs's closed loop (rendering, perception,
// motors, recording, metrics), from a program linked against the installed
// package: a plain PBVS on the hand task, without joint-limit avoidance and
// without the gaze task, run on a shipped scenario.
//   my_controller SCENARIO.yaml SECONDS
// Prints the status and the true hand error at the start and the end; exits 0
// when the error decreased.
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <reemvs/run/runner.hpp>
#include <reemvs/scenario/scenario.hpp>

#include "plain_pbvs.hpp"


int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: my_controller SCENARIO.yaml SECONDS\n");
    return 2;
  }
  reemvs::Scenario s = reemvs::loadScenario(argv[1]);
  s.perception.mode = reemvs::PerceptionMode::Ideal;
  s.stop.duration_s = std::atof(argv[2]);
  reemvs::RunOptions opt;
  opt.controller = [](reemvs::ModelPtr nominal, const reemvs::ControlParams& p) {
    return std::make_unique<consumer::PlainPbvs>(std::move(nominal), p);
  };
  const reemvs::RunResult r = reemvs::runScenario(s, opt);
  if (r.trace.empty()) return 1;
  std::printf("status %s after %.1f s: true hand error %.1f mm -> %.1f mm\n", reemvs::toString(r.status), r.sim_time_s,
              1e3 * r.trace.front().true_err_t, 1e3 * r.trace.back().true_err_t);
  return r.trace.back().true_err_t < r.trace.front().true_err_t ? 0 : 1;
}
