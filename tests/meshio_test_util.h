// What the tests of the mesh and animation readers share.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "mesh_io.h"

namespace d3dmc::test {

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The message of the MeshIoError that `action` throws; fails the test if it throws nothing.
inline std::string error_of(const std::function<void()>& action) {
  try {
    action();
  } catch (const meshio::MeshIoError& error) {
    return error.what();
  }
  ADD_FAILURE() << "expected a MeshIoError";
  return {};
}

}  // namespace d3dmc::test
