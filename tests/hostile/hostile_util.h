#pragma once
/// @file hostile_util.h
/// Helpers of the hostile-input tests: "throws exactly this core exception type, and its
/// message names what and where".

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <initializer_list>
#include <string>
#include <string_view>
#include <typeinfo>

#include "core/io/mesh_io.h"
#include "core/util/errors.h"

namespace remesh::hostile {

/// The vertices of one OBJ triangle (lines 1-3), for OBJ inputs built by appending faces.
inline const std::string kTri = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

/// The message of the E thrown by f(); a test failure (and "") when f() throws something else
/// or nothing. Every string of `names` must appear in the message.
template <class E, class F>
std::string expect_throws(F&& f, std::initializer_list<std::string_view> names = {}) {
  std::string msg;
  try {
    f();
    ADD_FAILURE() << "expected " << typeid(E).name() << ", nothing was thrown";
    return "";
  } catch (const E& e) {
    msg = e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected " << typeid(E).name() << ", got " << typeid(e).name() << ": "
                  << e.what();
    return "";
  }
  for (std::string_view n : names)
    EXPECT_THAT(msg, ::testing::HasSubstr(std::string(n))) << "message does not name " << n;
  return msg;
}

/// f() either succeeds or throws one of the core's input errors (InvalidInput, TopologyError,
/// LimitExceeded) with a non-empty message; returns true when it succeeded.
template <class F>
bool succeeds_or_typed_error(F&& f, const std::string& context) {
  try {
    f();
    return true;
  } catch (const InvalidInput& e) {
    EXPECT_FALSE(std::string_view(e.what()).empty()) << context;
  } catch (const TopologyError& e) {
    EXPECT_FALSE(std::string_view(e.what()).empty()) << context;
  } catch (const LimitExceeded& e) {
    EXPECT_FALSE(std::string_view(e.what()).empty()) << context;
  } catch (const std::exception& e) {
    ADD_FAILURE() << context << ": untyped exception " << typeid(e).name() << ": " << e.what();
  }
  return false;
}

inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

/// Upper-case name the decoders put in front of their messages.
inline std::string format_label(io::MeshFormat f) {
  switch (f) {
    case io::MeshFormat::obj: return "OBJ";
    case io::MeshFormat::draco: return "Draco";
    case io::MeshFormat::ply: return "PLY";
    case io::MeshFormat::off: return "OFF";
    case io::MeshFormat::stl: return "STL";
    case io::MeshFormat::glb: return "glTF";
  }
  return "?";
}

}  // namespace remesh::hostile
