// The test suites' shared OpenGL renderer: one per test process, created on first use, and the
// reason there is none (the suites skip with it on a machine without EGL).
#pragma once

#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "md2/md2.hpp"

namespace md2test {

inline md2::Renderer* renderer() {
  static std::string why;
  static std::unique_ptr<md2::Renderer> r = md2::Renderer::create(why);
  return r.get();
}

inline const std::string& why_no_gl() {
  static std::string why;
  if (!renderer() && why.empty()) md2::Renderer::create(why);
  return why;
}

}  // namespace md2test

#define NEED_GL() \
  if (!md2test::renderer()) GTEST_SKIP() << "no OpenGL context, render tests skipped: " << md2test::why_no_gl()
