// The exit status of a command run by `body` (which returns it): 0 on success, 2 for bad input
// (an InputError, whose message already names the file), 1 for any other failure. Messages go
// to stderr.
#pragma once
#include <fmt/core.h>

#include <cstdio>
#include <exception>

#include "core/error.h"

namespace tray {

template <typename Body>
int exit_status_of(Body&& body) {
  try {
    return body();
  } catch (const InputError& e) {
    fmt::print(stderr, "{}\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    fmt::print(stderr, "tray: error: {}\n", e.what());
    return 1;
  }
}

}  // namespace tray
