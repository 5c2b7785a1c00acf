#include "server/cli_input.hpp"

#include "common/format.hpp"
#include "common/input_error.hpp"
#include "server/session_logic.hpp"

namespace wavebroker::server {

void check_default_source(const nlohmann::json& spec, const waves::SourcePolicy& sessions, double g) {
  // Checked as a session would build it, but writing nothing: every session builds its own, so a
  // record file named here would be refused to all but the first.
  waves::SourcePolicy policy = sessions;
  policy.files.write_dir.clear();
  std::string at_one_metre;
  for (double depth : {1.0, 0.1, 10.0, 100.0}) {
    protocol::Scene scene;
    scene.depth = depth;
    scene.g = g;
    try {
      make_session_source(spec, scene, "--source", policy);
      return;
    } catch (const InputError& e) {
      if (at_one_metre.empty()) at_one_metre = e.what();
    }
  }
  throw InputError(at_one_metre + " (checked in still water 0.1 to 100 m deep)");
}

}  // namespace wavebroker::server
