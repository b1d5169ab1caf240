#include "core/runtime.h"

#include <algorithm>
#include <exception>

#include "core/stage_timer.h"

namespace vwc::core {

// --- the stages -----------------------------------------------------------------------------

void ObjectDetector::SetPointCloud(std::vector<Eigen::Vector3f> obstacles) {
  std::lock_guard lock(obstacle_cloud_mutex_);
  obstacle_cloud_ = std::move(obstacles);
}

void ObjectDetector::SetMVP(const Eigen::Matrix4f& mvp) {
  std::lock_guard lock(obstacle_cloud_mutex_);
  mvp_ = mvp;
}

std::vector<Eigen::Vector4f> ConservativePolarHistogram::GetObstacleCentroids() {
  return Compute().centroids;
}

PolarHistogram ConservativePolarHistogram::Compute() {
  std::lock_guard lock(obstacle_cloud_mutex_);
  // the cloud is in the translated OpenGL world already: no transform (§3.3.1)
  if (mvp_.isIdentity(0.0f)) return ComputePolarHistogram(obstacle_cloud_, params_);
  // else transform to the translated OpenGL world first (Listing 4.4, transformPoint)
  std::vector<Eigen::Vector3f> points_gl;
  points_gl.reserve(obstacle_cloud_.size());
  for (const Eigen::Vector3f& p : obstacle_cloud_)
    points_gl.push_back((mvp_ * p.homogeneous()).head<3>());
  return ComputePolarHistogram(points_gl, params_);
}

WarningStageResult RunWarningStage(ConservativePolarHistogram& detector,
                                   std::vector<Eigen::Vector3f> obstacles_gl,
                                   const DeviceState& device, const Hazard& hazard,
                                   const std::vector<WarningModule*>& modules) {
  WarningStageResult result;
  // the object detector: the Conservative Polar Histogram of the obstacles (§3.3.1)
  const auto start = StageClock::now();
  detector.SetPointCloud(std::move(obstacles_gl));
  detector.SetMVP(Eigen::Matrix4f::Identity());
  result.cph = detector.Compute();
  result.cph_ms = MsSince(start);
  // each warning module in turn (§3.4.3, Listing 3.6)
  for (WarningModule* module : modules) module->Warn(result.cph.centroids, device);
  // then where the floor ahead ends (core/hazard.h)
  for (WarningModule* module : modules) module->WarnHazard(hazard, device);
  return result;
}

// --- Point Cloud Provider -------------------------------------------------------------------

PointCloudProvider::SubscriptionId PointCloudProvider::Subscribe(Subscriber subscriber) {
  std::lock_guard lock(subscribers_mutex_);
  const SubscriptionId id = next_id_++;
  subscribers_.emplace_back(id, std::move(subscriber));
  return id;
}

void PointCloudProvider::Unsubscribe(SubscriptionId id) {
  // waits for a Publish that is calling the subscribers
  std::lock_guard lock(subscribers_mutex_);
  std::erase_if(subscribers_, [id](const auto& s) { return s.first == id; });
}

std::uint64_t PointCloudProvider::Publish(SensorFrame frame) {
  auto shared = std::make_shared<const SensorFrame>(std::move(frame));
  std::uint64_t sequence = 0;
  {
    // TangoSupport_updatePointCloud: the new frame is the latest (Listing 3.3)
    std::lock_guard lock(latest_mutex_);
    sequence = latest_.sequence + 1;
    latest_ = {std::move(shared), sequence};
  }
  // call the subscribed functions (Listing 3.3)
  std::lock_guard lock(subscribers_mutex_);
  for (const auto& [id, subscriber] : subscribers_) subscriber();
  return sequence;
}

PublishedFrame PointCloudProvider::Latest() const {
  std::lock_guard lock(latest_mutex_);
  return latest_;
}

// --- Ground Detection worker ----------------------------------------------------------------

GroundDetectionWorker::GroundDetectionWorker(PointCloudProvider& provider, GroundStage stage)
    : provider_(provider), stage_(std::move(stage)), thread_([this] { Run(); }) {
  // §3.4.2: the worker subscribes itself, a functor, to the provider
  subscription_ = provider_.Subscribe([this] { (*this)(); });
}

GroundDetectionWorker::~GroundDetectionWorker() { Stop(); }

void GroundDetectionWorker::operator()() {
  // Listing 3.4: no processing here, only wake up the thread loop
  {
    std::lock_guard lock(wake_mutex_);
    pending_ = true;
  }
  wake_cv_.notify_all();
}

void GroundDetectionWorker::Stop() {
  std::lock_guard stop_lock(stop_mutex_);
  // no more callbacks into this object
  if (subscription_) provider_.Unsubscribe(*subscription_);
  subscription_.reset();
  // wake the thread loop and let it end
  {
    std::lock_guard lock(wake_mutex_);
    stop_ = true;
  }
  wake_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
  // release anyone waiting for a result
  {
    std::lock_guard lock(result_mutex_);
    stopped_ = true;
  }
  result_cv_.notify_all();
}

void GroundDetectionWorker::Run() {
  std::uint64_t last_sequence = 0;
  for (;;) {
    // sleep until notified of a new frame, or told to stop
    {
      std::unique_lock lock(wake_mutex_);
      wake_cv_.wait(lock, [this] { return stop_ || pending_; });
      if (stop_) return;
      pending_ = false;
    }
    // fetch the latest frame (Listing 3.4); a frame seen already needs no work
    const PublishedFrame latest = provider_.Latest();
    if (latest.frame == nullptr || latest.sequence == last_sequence) continue;
    last_sequence = latest.sequence;
    Process(latest);
  }
}

void GroundDetectionWorker::Process(const PublishedFrame& frame) {
  // the ground stage, on this thread, outside the lock (§3.2)
  std::optional<GroundStageResult> result;
  try {
    result = stage_(*frame.frame);
  } catch (const std::exception&) {
    result.reset();
  }
  // swap the result in under the lock, and tell the waiters
  {
    std::lock_guard lock(result_mutex_);
    handled_sequence_ = frame.sequence;
    if (result) {
      result_ = std::move(result);
      result_sequence_ = frame.sequence;
      result_timestamp_s_ = frame.frame->timestamp_s;
      ++processed_;
    } else {
      ++failed_;
    }
  }
  result_cv_.notify_all();
}

GroundSnapshot GroundDetectionWorker::Snapshot() const {
  return SnapshotNewerThan(0).value_or(GroundSnapshot{});
}

std::optional<GroundSnapshot> GroundDetectionWorker::SnapshotNewerThan(
    std::uint64_t sequence) const {
  std::lock_guard lock(result_mutex_);
  if (!result_ || result_sequence_ <= sequence) return std::nullopt;
  // a deep copy: the next frame may replace the result while the copy is in use (§3.4.2)
  GroundSnapshot snapshot;
  snapshot.sequence = result_sequence_;
  snapshot.timestamp_s = result_timestamp_s_;
  snapshot.obstacles_gl = result_->ground.obstacles_gl;
  snapshot.device = result_->device;
  snapshot.hazard = result_->hazard;
  return snapshot;
}

std::optional<GroundStageResult> GroundDetectionWorker::LatestResult() const {
  std::lock_guard lock(result_mutex_);
  return result_;
}

std::uint64_t GroundDetectionWorker::ProcessedFrames() const {
  std::lock_guard lock(result_mutex_);
  return processed_;
}

std::uint64_t GroundDetectionWorker::FailedFrames() const {
  std::lock_guard lock(result_mutex_);
  return failed_;
}

bool GroundDetectionWorker::WaitForSequence(std::uint64_t sequence,
                                            std::chrono::milliseconds timeout) const {
  std::unique_lock lock(result_mutex_);
  result_cv_.wait_for(lock, timeout, [&] { return stopped_ || handled_sequence_ >= sequence; });
  return handled_sequence_ >= sequence;
}

// --- Warning worker -------------------------------------------------------------------------

WarningWorker::WarningWorker(const GroundDetectionWorker& ground,
                             std::vector<WarningModule*> modules, WarningWorkerParams params)
    : ground_(ground),
      modules_(std::move(modules)),
      params_(params),
      detector_(params.cph),
      thread_([this] { Run(); }) {}

WarningWorker::~WarningWorker() { Stop(); }

void WarningWorker::Stop() {
  std::lock_guard stop_lock(stop_mutex_);
  {
    std::lock_guard lock(mutex_);
    stop_ = true;
  }
  wake_cv_.notify_all();
  delivered_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void WarningWorker::Run() {
  const auto interval = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(std::max(params_.poll_interval_s, 0.0)));
  std::uint64_t last_sequence = 0;
  std::unique_lock lock(mutex_);
  while (!stop_) {
    lock.unlock();
    // poll the Ground Detection worker (§3.4): a deep copy, if there is a new result
    if (std::optional<GroundSnapshot> snapshot = ground_.SnapshotNewerThan(last_sequence)) {
      last_sequence = snapshot->sequence;
      // one warning cycle: the CPH, then every warning module (§3.4.3)
      RunWarningStage(detector_, std::move(snapshot->obstacles_gl), snapshot->device,
                      snapshot->hazard, modules_);
      {
        std::lock_guard delivered_lock(mutex_);
        ++cycles_;
        last_sequence_ = last_sequence;
      }
      delivered_cv_.notify_all();
    }
    // wait for the next poll, or to be stopped
    lock.lock();
    wake_cv_.wait_for(lock, interval, [this] { return stop_; });
  }
}

std::uint64_t WarningWorker::WarningCycles() const {
  std::lock_guard lock(mutex_);
  return cycles_;
}

std::uint64_t WarningWorker::LastSequence() const {
  std::lock_guard lock(mutex_);
  return last_sequence_;
}

bool WarningWorker::WaitForSequence(std::uint64_t sequence,
                                    std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  delivered_cv_.wait_for(lock, timeout, [&] { return stop_ || last_sequence_ >= sequence; });
  return last_sequence_ >= sequence;
}

// --- lockstep -------------------------------------------------------------------------------

FrameResult LockstepDriver::Step(const SensorFrame& frame) {
  // the Ground Detection worker's stage (§3.4.2)
  GroundStageResult ground = stage_(frame);
  // the Warning worker's cycle (§3.4.3)
  WarningStageResult warning = RunWarningStage(detector_, ground.ground.obstacles_gl, ground.device,
                                               ground.hazard, modules_);
  FrameResult result;
  result.ground = std::move(ground.ground);
  result.cph = std::move(warning.cph);
  result.device = ground.device;
  result.hazard = ground.hazard;
  result.floor_profile = std::move(ground.floor_profile);
  result.hazard_ms = ground.hazard_ms;
  result.cph_ms = warning.cph_ms;
  return result;
}

}  // namespace vwc::core
