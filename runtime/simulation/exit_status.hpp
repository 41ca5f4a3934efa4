// How a run ends for the shell, shared by every simulator's main() and by `dyson run`'s
// in-process (JIT) runs, so that both report the same way: `body`'s own status when it returns;
// 1 for a user's error (printed as `error: ...`, one per line), 2 for an internal error (a bug
// in Dyson: any other exception, reported with `activity`, what was being done), 128 + the
// signal for a run stopped by SIGINT (130) or SIGTERM (143). No exception escapes.
#pragma once

#include <functional>
#include <string>

namespace dyson::runtime::simulation {

int exit_status_of(const std::function<int()>& body, const std::string& activity) noexcept;

}  // namespace dyson::runtime::simulation
