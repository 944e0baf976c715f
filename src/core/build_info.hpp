#pragma once
// What this binary was built from and with, recorded beside every run.

namespace mixsph::build {

const char* version();    // project version
const char* commit();     // git describe of the source tree
const char* precision();  // "float" or "double"
const char* buildType();  // CMake build type
bool nativeTuning();      // -march=native
const char* compiler();

}  // namespace mixsph::build
