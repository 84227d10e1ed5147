#pragma once
// What a reader refuses: the message of the InputError f() throws, "(no error)" when it accepts.
#include <string>

#include "engine/types.hpp"

namespace marsadcs::test {

template <class F>
std::string refusal_of(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace marsadcs::test
