// formsim::Trial, the public facade (formsim/trial.h), over eval::Trial: a world loaded with its
// overrides, an EGL context of its own, and the control point exposed between
// eval::Trial::begin_tick() and end_tick().
#include "formsim/trial.h"

#include <algorithm>

#include "core/diagnostics.h"
#include "eval/trial.h"
#include "io/atomic_file.h"
#include "io/trial_record.h"
#include "io/world_json.h"
#include "io/world_loader.h"
#include "plugin/plugin_set.h"
#include "render/renderer.h"

namespace formsim {
namespace {

render::EglPlatform platform_of(const std::string& egl) {
  if (egl == "auto") return render::EglPlatform::automatic;
  if (egl == "device") return render::EglPlatform::device;
  if (egl == "surfaceless") return render::EglPlatform::surfaceless;
  throw InputError("formsim::Trial: error: egl must be auto, device or surfaceless, not '" + egl +
                   "'");
}

std::string without_last_newline(std::string text) {
  if (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

}  // namespace

struct Trial::Impl {
  model::World world;
  std::unique_ptr<render::GlContext> gl;
  plugin::PluginSet plugins;  // the world's plugins (controller.robots, detector.robots)
  std::unique_ptr<eval::Trial> trial;
  std::map<int, Observation> observations;
  bool observed = false;                  // `observations` is the current control point's
  std::optional<io::TrialRecord> record;  // once finished

  // GL calls go to the current context: with several trials on one thread, make this one's
  // (every time: creating or destroying another trial's context changes what is current).
  void make_current() { gl->make_current(); }
  int index_of(int id) const {
    const int i = trial->robot_index(id);
    if (i < 0) throw Error("formsim::Trial: no robot " + std::to_string(id));
    return i;
  }
  const io::TrialRecord& finished() {
    if (!record) {
      make_current();
      record = trial->finish();
    }
    return *record;
  }
};

Trial::Trial(const std::filesystem::path& world_file, const TrialOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  const render::EglPlatform platform = platform_of(options.egl);
  Diagnostics diags;
  auto world = io::load_world(world_file.string(), options.overrides, diags);
  if (!world) throw InputError(without_last_newline(diags.format_all()));
  m.world = std::move(*world);
  m.plugins = plugin::PluginSet::load(m.world, diags);
  if (!diags.ok()) throw InputError(without_last_newline(diags.format_all()));
  m.gl = render::GlContext::create(platform);
  eval::TrialConfig config;
  config.seed = options.seed;
  config.video_path = options.video_path;
  config.make_controller = [&m](int id) { return m.plugins.make_controller(id); };
  config.make_detector = [&m](int id) { return m.plugins.make_detector(id); };
  m.trial = std::make_unique<eval::Trial>(m.world, config, *m.gl);
}

Trial::~Trial() {
  if (impl_ && impl_->gl) impl_->make_current();  // the renderer's GL objects go with it
}

const std::map<int, Observation>& Trial::observations() {
  Impl& m = *impl_;
  if (m.observed) return m.observations;
  m.observations.clear();
  if (!m.record) {
    m.make_current();
    m.trial->begin_tick();
  }
  if (!done()) {
    const auto& obs = m.trial->observations();
    for (const auto& r : m.trial->robots())
      if (r.alive) m.observations.emplace(r.id, obs[static_cast<std::size_t>(m.index_of(r.id))]);
  }
  m.observed = true;
  return m.observations;
}

void Trial::step(const std::map<int, Command>& commands) {
  Impl& m = *impl_;
  if (done()) return;
  std::vector<std::optional<Command>> external;
  for (const auto& [id, command] : commands) {
    const int i = m.index_of(id);
    if (!m.trial->robots()[static_cast<std::size_t>(i)].alive)
      throw Error("formsim::Trial: robot " + std::to_string(id) + " is no longer in the trial");
    if (external.size() <= static_cast<std::size_t>(i)) external.resize(i + 1u);
    external[static_cast<std::size_t>(i)] = command;
  }
  // Observations held here would keep the camera from reusing their frames.
  m.observations.clear();
  m.observed = false;
  m.make_current();
  m.trial->end_tick(external);
}

void Trial::run() {
  while (!done()) step();
}

bool Trial::done() const { return impl_->record.has_value() || impl_->trial->done(); }
bool Trial::failed() const { return impl_->trial->failed(); }
double Trial::time_s() const { return impl_->trial->time_s(); }

std::vector<int> Trial::robot_ids() const {
  std::vector<int> ids;
  for (const auto& r : impl_->trial->robots())
    if (r.alive) ids.push_back(r.id);
  std::sort(ids.begin(), ids.end());
  return ids;
}

void Trial::set_controller(int id, std::unique_ptr<Controller> controller) {
  impl_->trial->set_controller(impl_->index_of(id), std::move(controller));
}

void Trial::set_detector(int id, std::unique_ptr<Detector> detector) {
  impl_->trial->set_detector(impl_->index_of(id), std::move(detector));
}

const Telemetry& Trial::telemetry(int id) const {
  return impl_->trial->robots()[static_cast<std::size_t>(impl_->index_of(id))].telemetry;
}

GroundTruth Trial::ground_truth(int id) const {
  return impl_->trial->ground_truth(impl_->index_of(id));
}

std::string Trial::summary_json() { return io::summary_json(impl_->finished().summary); }

void Trial::write_outputs(const std::filesystem::path& dir) {
  Impl& m = *impl_;
  io::prepare_output_dir(dir);
  io::write_world_json(dir, m.world);
  io::write_trial_outputs(dir, m.finished());
}

}  // namespace formsim
