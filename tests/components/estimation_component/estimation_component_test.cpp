// The estimation component on a real DDS bus: StereoCentroids from another participant in, BladeState and
// RotorHarmonics out to a subscriber, processed on the component's strand of a running io_context.
#include <gtest/gtest.h>
#include <unistd.h>

#include <boost/asio/post.hpp>
#include <chrono>

#include <condition_variable>
#include <future>
#include <mutex>
#include <thread>

#include "components/estimation/estimation_component.hpp"
#include "simulation/centroid_projector.hpp"
#include "simulation/rotor_model.hpp"
#include "simulation/virtual_installation.hpp"
#include "tests/support/requirement_tag.hpp"
#include "tests/support/wire_centroids.hpp"

using namespace std::chrono_literals;
namespace est = rsms::estimation;
namespace sim = rsms::simulation;

namespace {

rsms::dds::ParticipantOptions options(const char* name) {
  rsms::dds::ParticipantOptions o;
  o.domain_id = 60 + static_cast<int>(getpid() % 150);
  o.partition = "rsms-estimation-" + std::to_string(getpid());
  o.name = name;
  return o;
}

rsms::StereoCentroids centroids(const sim::CentroidProjector& projector, const sim::BladeMotion& motion,
                                std::uint32_t rev, int k) {
  const double psi = 2 * 3.14159265358979323846 * k / 7.0;
  const auto pose = sim::blade_pose_at(motion, psi);
  const auto sample = projector.project(sim::blade_rotation(pose.lag_deg, pose.flap_deg, pose.pitch_deg), pose.t_mm,
                                        sim::ProjectionOptions{0.02, sim::BlobFault::kNone, rev * 7u + k});
  rsms::StereoCentroids c = rsms::test::to_wire_centroids(sample);
  c.seq_no(rev * 7u + static_cast<unsigned>(k));
  c.revolution(rev);
  c.k(static_cast<std::uint16_t>(k));
  c.azimuth_deg(360.0 * k / 7);
  c.trigger_time_ns((rev * 7 + k) * 29'254'000LL);
  return c;
}

}  // namespace

TEST(EstimationComponent, CentroidsFromTheBusBecomeBladeStatesAndHarmonicsOnTheBus) {
  RSMS_VERIFIES("LLR-EST-102", "HLR-PUB-001");
  const auto rig = sim::default_virtual_installation();
  const auto target = sim::target_for(rig, est::Pattern::C);
  const sim::CentroidProjector projector(rig.stereo, target);
  const sim::BladeMotion motion;

  rsms::platform::Runtime runtime(1);
  rsms::dds::DdsParticipant estimation_side(options("estimation"));
  est::EstimationComponent component(runtime.make_strand(), estimation_side,
                                     est::EstimationStage(est::SampleEstimator(rig.stereo, target), 7),
                                     est::EstimationRole::kPrimary);
  component.subscribe_to_centroids(estimation_side);

  rsms::dds::DdsParticipant consumer(options("consumer"));
  std::mutex mutex;
  std::condition_variable changed;
  std::vector<rsms::BladeState> states;
  std::vector<rsms::RotorHarmonics> harmonics;
  rsms::dds::TypedReader<rsms::BladeStatePubSubType> state_reader(consumer, rsms::dds::kBladeStateTopic,
                                                                  {[&](rsms::BladeState&& s) {
                                                                     const std::lock_guard lock(mutex);
                                                                     states.push_back(std::move(s));
                                                                     changed.notify_all();
                                                                   },
                                                                   {}});
  rsms::dds::TypedReader<rsms::RotorHarmonicsPubSubType> harmonics_reader(consumer, rsms::dds::kRotorHarmonicsTopic,
                                                                          {[&](rsms::RotorHarmonics&& h) {
                                                                             const std::lock_guard lock(mutex);
                                                                             harmonics.push_back(std::move(h));
                                                                             changed.notify_all();
                                                                           },
                                                                           {}});
  rsms::dds::TypedWriter<rsms::StereoCentroidsPubSubType> acquisition(consumer, rsms::dds::kStereoCentroidsTopic);

  std::thread io([&] { runtime.run(30s); });
  // Discovery completes on each side at its own time: a sample written before the component's BladeState writer
  // knows this reader is gone for good (VOLATILE). Warm up until one probe sample has made the whole round trip.
  bool warm = false;
  for (int i = 0; i < 200 && !warm; ++i) {
    auto probe = centroids(projector, motion, 90 + static_cast<std::uint32_t>(i), 6);  // k = 6 closes its revolution
    probe.seq_no(100000 + static_cast<std::uint64_t>(i));
    acquisition.write(probe);
    std::unique_lock lock(mutex);
    warm = changed.wait_for(lock, 50ms, [&] { return !states.empty(); });
  }
  ASSERT_TRUE(warm) << "no BladeState came back from the component";
  std::this_thread::sleep_for(100ms);
  std::uint64_t triggers_before = 0, valid_before = 0;
  {
    const std::lock_guard lock(mutex);
    states.clear();
    harmonics.clear();
  }
  std::promise<void> counted;
  boost::asio::post(runtime.context(), [&] { counted.set_value(); });  // the probes are processed by now
  counted.get_future().wait();
  triggers_before = component.counters().triggers;
  valid_before = component.counters().valid;

  for (std::uint32_t rev = 0; rev < 3; ++rev) {
    for (int k = 0; k < 7; ++k) acquisition.write(centroids(projector, motion, rev, k));
  }
  {
    std::unique_lock lock(mutex);
    EXPECT_TRUE(changed.wait_for(lock, 10s, [&] { return states.size() >= 21 && harmonics.size() >= 3; }))
        << states.size() << " states, " << harmonics.size() << " harmonics";
  }
  runtime.stop();
  io.join();

  ASSERT_EQ(states.size(), 21u);
  for (std::size_t i = 0; i < states.size(); ++i) {
    EXPECT_EQ(states[i].seq_no(), i);
    EXPECT_EQ(states[i].status(), rsms::sample_status::VALID) << states[i].reason();
    const auto truth = sim::blade_pose_at(motion, 2 * 3.14159265358979323846 * static_cast<double>(i % 7) / 7.0);
    EXPECT_NEAR(states[i].flap_deg(), truth.flap_deg, 0.05);
  }
  ASSERT_EQ(harmonics.size(), 3u);
  EXPECT_NEAR(harmonics[2].flap().mean_deg(), motion.flap.mean_deg, 0.05);
  EXPECT_NEAR(harmonics[2].flap().cos_deg()[0], motion.flap.c1_deg, 0.05);
  EXPECT_NEAR(harmonics[2].flap().sin_deg()[0], motion.flap.s1_deg, 0.05);
  EXPECT_EQ(component.counters().triggers - triggers_before, 21u);
  EXPECT_EQ(component.counters().valid - valid_before, 21u);
}
