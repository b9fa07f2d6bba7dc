// rsms_acquisition_throughput: the acquisition path under load (LLR-ACQ-023). Two simulated cameras write
// real 8-blob frames into pseudo-terminals at --rate stereo frames per second; the acquisition component reads
// the slave sides, decodes, pairs and converts to StereoCentroids on ONE thread (its own io_context), whose
// CPU time is measured. The triggers come from an external trigger source (TriggerSource::kExternal): a
// timer on a second thread, standing for a hardware trigger generator, issues trigger i at t0 + i / rate,
// tells the acquisition (on_external_trigger) and strobes both cameras, which run on that thread too. The
// 1/rev pulse -> trigger generator path is not measured here (at 300x the real rate it would be fed by
// thread-scheduling jitter of a sizeable fraction of the 0.7 ms revolution: TriggerGenerator tests cover it).
// --timeout-ms: the assembler's timeout (default 200 ms: the worst scheduling stall tolerated on a shared
// machine); max_pending is sized to twice rate x timeout so that the timeout, not the capacity, decides.
// Reports the achieved rate, loss, the acquisition thread's CPU share and the latency from the last byte
// read to the sink. Exit 1 on any loss or if the achieved rate is below 99 % of the requested one.
//
// --blades N: N stereo systems on one host (issue 9 scaling): N acquisition components, each with its own two
// cameras and ptys, all on the one measured thread and all triggered together, --rate per blade.
// --estimate: the cameras send the virtual rig's target projected at a trimmed-flight revolution, and the sink
// runs each blade's EstimationStage on the same thread (the whole host chain of `rsms run` but the DDS writes).
//
// Run: rsms_acquisition_throughput [--rate 10000] [--duration 10] [--timeout-ms 200] [--blades N] [--estimate]
#include <time.h>

#include <stdlib.h>
#include <algorithm>

#include <boost/asio/io_context.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include "components/acquisition/acquisition_component.hpp"
#include "components/estimation/estimation_stage.hpp"
#include "simulation/centroid_projector.hpp"
#include "simulation/rotor_model.hpp"
#include "simulation/simulated_camera.hpp"
#include "simulation/virtual_installation.hpp"

namespace {

using namespace std::chrono_literals;
using namespace rsms;

double thread_cpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + static_cast<double>(ts.tv_nsec) * 1e-9;
}

void eight_blobs(const acquisition::Trigger& t, std::uint8_t camera, acquisition::CameraFrame& f) {
  f.blob_count = 8;
  for (int i = 0; i < 8; ++i) {
    f.blobs[i] = {100.0F + 40.0F * static_cast<float>(i % 4) + 0.01F * static_cast<float>(t.seq_no % 100),
                  200.0F + 40.0F * static_cast<float>(i / 4) + camera, 300.0F + static_cast<float>(i)};
  }
}

std::string load_text() {
  double l[3] = {0, 0, 0};
  if (getloadavg(l, 3) != 3) return "?";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f %.2f %.2f", l[0], l[1], l[2]);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  double rate = 10000.0;
  double duration_s = 10.0;
  double timeout_ms = 200.0;
  int blades = 1;
  bool estimate = false;
  for (int i = 1; i < argc; ++i) {
    const bool has_value = i + 1 < argc;
    if (std::strcmp(argv[i], "--estimate") == 0) {
      estimate = true;
    } else if (has_value && std::strcmp(argv[i], "--rate") == 0) {
      rate = std::atof(argv[++i]);
    } else if (has_value && std::strcmp(argv[i], "--duration") == 0) {
      duration_s = std::atof(argv[++i]);
    } else if (has_value && std::strcmp(argv[i], "--timeout-ms") == 0) {
      timeout_ms = std::atof(argv[++i]);
    } else if (has_value && std::strcmp(argv[i], "--blades") == 0) {
      blades = std::atoi(argv[++i]);
    } else {
      rate = -1.0;  // unknown option or missing value: the usage below
      break;
    }
  }
  if (!(rate > 0.0 && duration_s > 0.0 && timeout_ms > 0.0 && blades >= 1 && blades <= 16)) {
    std::fprintf(stderr,
                 "usage: rsms_acquisition_throughput [--rate FRAMES_PER_S] [--duration S] [--timeout-ms MS] "
                 "[--blades 1..16] [--estimate]\n");
    return 2;
  }
  const std::string load_start = load_text();
  char templ[] = "/tmp/rsms-throughput-XXXXXX";
  const std::filesystem::path dir = mkdtemp(templ);
  boost::asio::io_context hardware;     // cameras and the external trigger source (second thread)
  boost::asio::io_context acquisition;  // the measured path (this thread)

  // --estimate: one trimmed-flight revolution of the target as the cameras see it (7 triggers), exact.
  const auto rig = simulation::default_virtual_installation();
  const auto target = simulation::target_for(rig, estimation::Pattern::C);
  std::array<simulation::SimulatedSample, 7> revolution;
  if (estimate) {
    const simulation::CentroidProjector projector(rig.stereo, target);
    for (int k = 0; k < 7; ++k) {
      const auto pose = simulation::blade_pose_at(simulation::BladeMotion{}, 2.0 * M_PI * k / 7.0);
      revolution[static_cast<std::size_t>(k)] =
          projector.project(simulation::blade_rotation(pose.lag_deg, pose.flap_deg, pose.pitch_deg), pose.t_mm, {});
    }
  }
  const auto projected_blobs = [&revolution](const acquisition::Trigger& t, std::uint8_t camera,
                                             acquisition::CameraFrame& f) {
    const auto& blobs = (camera == 0 ? revolution[t.k % 7].left : revolution[t.k % 7].right).blobs;
    f.blob_count = static_cast<std::uint8_t>(blobs.size());
    for (std::size_t i = 0; i < blobs.size(); ++i) {
      f.blobs[i] = {static_cast<float>(blobs[i].uv.x()), static_cast<float>(blobs[i].uv.y()),
                    static_cast<float>(blobs[i].area_px)};
    }
  };

  struct Blade {
    std::array<std::unique_ptr<simulation::SimulatedCamera>, 2> cameras;
    std::unique_ptr<acquisition::AcquisitionComponent> acquisition;
    std::unique_ptr<estimation::EstimationStage> estimation;
  };
  std::vector<Blade> system(static_cast<std::size_t>(blades));
  acquisition::AcquisitionConfig ac;
  ac.trigger_source = acquisition::TriggerSource::kExternal;
  ac.assembler.timeout = std::chrono::nanoseconds(static_cast<std::int64_t>(timeout_ms * 1e6));
  ac.assembler.max_pending = static_cast<std::size_t>(2.0 * rate * timeout_ms * 1e-3) + 64;
  std::uint64_t samples = 0, complete = 0, valid = 0;
  std::vector<std::int64_t> latency_ns;  // last byte read -> sink
  latency_ns.reserve(static_cast<std::size_t>(rate * blades * duration_s * 1.1) + 1024);
  for (int b = 0; b < blades; ++b) {
    Blade& blade = system[static_cast<std::size_t>(b)];
    for (int cam = 0; cam < 2; ++cam) {
      simulation::SimulatedCameraConfig c;
      c.camera_id = static_cast<std::uint8_t>(cam);
      c.device_path = (dir / ("blade" + std::to_string(b) + (cam == 0 ? "-left" : "-right"))).string();
      c.processing_delay = 0ns;
      c.log_capacity = 1 << 16;
      c.max_queued_bytes = 4 << 20;
      blade.cameras[cam] = estimate ? std::make_unique<simulation::SimulatedCamera>(hardware, c, projected_blobs)
                                    : std::make_unique<simulation::SimulatedCamera>(hardware, c, eight_blobs);
      blade.cameras[cam]->start();
    }
    if (estimate) {
      blade.estimation =
          std::make_unique<estimation::EstimationStage>(estimation::SampleEstimator(rig.stereo, target), 7);
    }
    ac.serial_devices = {blade.cameras[0]->config().device_path, blade.cameras[1]->config().device_path};
    blade.acquisition = std::make_unique<acquisition::AcquisitionComponent>(
        acquisition, ac,
        [&, stage = blade.estimation.get()](const rsms::StereoCentroids& s) {
          ++samples;
          complete += s.complete();
          const auto now_ns = acquisition::AcquisitionComponent::now().count();
          if (stage != nullptr) {
            valid += stage->process(s, now_ns).state.status() == rsms::sample_status::VALID ? 1 : 0;
          }
          if (s.complete())
            latency_ns.push_back(acquisition::AcquisitionComponent::now().count() - s.frame_bytes_time_ns());
        },
        acquisition::AcquisitionComponent::TriggerOutput{});
  }

  // The sum of every blade's counters (what the report needs).
  struct Totals {
    std::uint64_t triggers = 0, samples = 0, paired = 0, missing = 0, rejected = 0, late = 0, overrun = 0,
                  external_rejected = 0;
  };
  const auto totals = [&system] {
    Totals t;
    for (const auto& blade : system) {
      const auto c = blade.acquisition->counters();
      t.triggers += c.triggers;
      t.samples += c.samples;
      t.paired += c.paired;
      t.missing += c.missing;
      t.external_rejected += c.external_triggers_rejected;
      for (const auto& cam : c.camera) {
        t.rejected += cam.decoder.frames_rejected() + cam.decoder.garbage_bytes;
        t.late += cam.assembler.late;
      }
      for (const auto& cam : blade.cameras) t.overrun += cam->log().counters().overrun;
    }
    return t;
  };

  // The external trigger source: trigger i at t0 + i / rate (revolution i / 7, k = i % 7), to every blade at
  // once. A late wake-up issues every trigger due by then, with its own time (a hardware generator's times do
  // not slip).
  const auto spacing = std::chrono::nanoseconds(static_cast<std::int64_t>(1e9 / rate));
  boost::asio::steady_timer trigger_timer(hardware);
  std::uint64_t next_trigger = 0;
  bool triggering = true;
  std::chrono::nanoseconds t0{0};
  std::function<void()> arm = [&] {
    const auto due = t0 + static_cast<std::int64_t>(next_trigger) * spacing;
    trigger_timer.expires_at(
        std::chrono::steady_clock::time_point(std::chrono::duration_cast<std::chrono::steady_clock::duration>(due)));
    trigger_timer.async_wait([&](const boost::system::error_code& ec) {
      if (ec || !triggering) return;
      const auto now = acquisition::AcquisitionComponent::now();
      while (t0 + static_cast<std::int64_t>(next_trigger) * spacing <= now) {
        acquisition::Trigger t;
        t.seq_no = next_trigger;
        t.revolution = static_cast<std::uint32_t>(next_trigger / 7);
        t.k = static_cast<std::uint16_t>(next_trigger % 7);
        t.time = t0 + static_cast<std::int64_t>(next_trigger) * spacing;
        t.azimuth_deg = 360.0 * t.k / 7.0;
        for (auto& blade : system) {
          blade.acquisition->on_external_trigger(t);  // posted before the cameras can write: the sample is open
          for (auto& c : blade.cameras) c->on_trigger(t);
        }
        ++next_trigger;
      }
      arm();
    });
  };
  for (auto& blade : system) blade.acquisition->start();
  acquisition.run_for(100ms);  // the links open
  t0 = acquisition::AcquisitionComponent::now() + 10ms;
  boost::asio::post(hardware, [&] { arm(); });
  auto hw_guard = boost::asio::make_work_guard(hardware);
  std::thread hw([&] { hardware.run(); });

  // Warm-up, then the measured window.
  acquisition.run_for(500ms);
  const Totals c0 = totals();
  const std::uint64_t samples0 = samples, complete0 = complete, valid0 = valid;
  latency_ns.clear();
  const double cpu0 = thread_cpu_s();
  const auto wall0 = std::chrono::steady_clock::now();
  acquisition.run_for(std::chrono::milliseconds(static_cast<std::int64_t>(duration_s * 1000)));
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  const double cpu_s = thread_cpu_s() - cpu0;
  const Totals c1 = totals();
  const std::uint64_t window_samples = samples - samples0, window_complete = complete - complete0;
  const std::uint64_t window_valid = valid - valid0;

  // End: no more triggers; drain; stop.
  boost::asio::post(hardware, [&] {
    triggering = false;
    trigger_timer.cancel();
  });
  acquisition.run_for(20ms);
  for (auto& blade : system) blade.acquisition->stop_triggers();
  const auto drain_end = std::chrono::steady_clock::now() + 2s;
  while (samples < totals().triggers && std::chrono::steady_clock::now() < drain_end) acquisition.run_for(5ms);
  std::size_t stopped = 0;
  for (auto& blade : system) blade.acquisition->stop([&] { ++stopped; });
  while (stopped < system.size()) acquisition.run_for(5ms);
  acquisition.run_for(20ms);
  const Totals end = totals();
  for (auto& blade : system) {
    for (auto& c : blade.cameras) c->stop();
  }
  hw_guard.reset();
  hardware.stop();
  hw.join();
  std::filesystem::remove_all(dir);

  std::sort(latency_ns.begin(), latency_ns.end());
  auto pct = [&](double p) {
    return latency_ns.empty()
               ? 0.0
               : static_cast<double>(latency_ns[static_cast<std::size_t>(p * (latency_ns.size() - 1))]) * 1e-3;
  };
  const double achieved = static_cast<double>(window_complete) / wall_s / blades;
  const std::uint64_t window_triggers = c1.triggers - c0.triggers;
  std::printf(
      "requested %.0f stereo frames/s per blade, %d blade(s), for %.1f s (external triggers, N = 7), %s; load "
      "average at start %s\n",
      rate, blades, wall_s,
      estimate ? "the virtual rig's target, estimated on the same thread" : "8-blob frames (61 bytes)",
      load_start.c_str());
  std::printf("measured window: triggers %llu, samples %llu, paired %llu -> %.0f paired stereo frames/s per blade\n",
              static_cast<unsigned long long>(window_triggers), static_cast<unsigned long long>(window_samples),
              static_cast<unsigned long long>(window_complete), achieved);
  std::printf(
      "whole run: triggers %llu, paired %llu, MISSING %llu, decoder rejections + garbage bytes %llu, "
      "camera overruns %llu, late %llu\n",
      static_cast<unsigned long long>(end.triggers), static_cast<unsigned long long>(end.paired),
      static_cast<unsigned long long>(end.missing), static_cast<unsigned long long>(end.rejected),
      static_cast<unsigned long long>(end.overrun), static_cast<unsigned long long>(end.late));
  std::printf(
      "external trigger source: issued %llu, rejected %llu; assembler timeout %.0f ms, max pending %zu; getloadavg "
      "at end: %s\n",
      static_cast<unsigned long long>(next_trigger), static_cast<unsigned long long>(end.external_rejected), timeout_ms,
      ac.assembler.max_pending, load_text().c_str());
  if (estimate) {
    std::printf("estimation on the same thread: %llu of %llu samples VALID in the window\n",
                static_cast<unsigned long long>(window_valid), static_cast<unsigned long long>(window_samples));
  }
  std::printf("acquisition thread: %.2f s CPU in %.2f s wall = %.0f %% of one core (%.1f us per stereo frame)\n", cpu_s,
              wall_s, 100.0 * cpu_s / wall_s, 1e6 * cpu_s / std::max<double>(1.0, window_samples));
  std::printf("per blade: %.3f %% of one core\n", 100.0 * cpu_s / wall_s / blades);
  std::printf("latency last byte read -> sink (us): p50 %.1f, p99 %.1f, max %.1f\n", pct(0.5), pct(0.99), pct(1.0));
  const bool all_valid = !estimate || window_valid == window_samples;
  const bool ok =
      end.missing == 0 && end.rejected == 0 && achieved >= 0.99 * rate && end.samples == end.triggers && all_valid;
  std::printf("%s: %.0f stereo frames/s per blade, loss %llu\n", ok ? "PASSED" : "FAILED", achieved,
              static_cast<unsigned long long>(end.missing));
  return ok ? 0 : 1;
}
