// One conformance case of the generator, and the generator's ways of making one, for the
// modules that add cases of a feature of their own.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "encoder.h"
#include "mesh_io.h"

namespace d3dmc::conformance {

struct Case {
  std::string name;         // <FEATURE>_<letter>_<rev>
  bool reject = false;
  std::string description;  // what it exercises
  std::string config;       // how it was made
  std::vector<uint8_t> stream;
  std::string decode_args;     // e.g. "--start 5"
  std::string expected_error;  // reject cases
};

struct CaseBuilders {
  // The first frames of samples/fox-walk.
  std::function<std::vector<meshio::Mesh>(size_t frames)> sample;
  // Encodes and insists that the decoder outputs the encoder's reconstruction.
  std::function<std::vector<uint8_t>(const std::vector<meshio::Mesh>& frames, const enc::EncoderConfig& config,
                                     const std::string& name)>
      encode;
  std::function<Case(const std::string& name, const std::string& description, const std::vector<meshio::Mesh>& frames,
                     const enc::EncoderConfig& config, const std::string& input, const std::string& overrides)>
      encoded_case;
  std::function<Case(const std::string& name, const std::string& error, const std::string& description,
                     std::vector<uint8_t> stream, const std::string& how)>
      reject_case;
};

}  // namespace d3dmc::conformance
