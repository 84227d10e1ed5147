#pragma once
/// marsadcs' own standard output, kept apart from what the user's code prints. A control-law
/// plug-in shares the process's C stdout (printf, puts, write(1, ...)): left there, its lines
/// would land inside `simulate > s.csv` or `mc --draw 1 > run1.toml`. So main, before anything
/// else, moves the real stdout to a private descriptor and points descriptor 1 at stderr:
/// whatever a plug-in (or a program marsadcs starts) prints on stdout reaches stderr, and
/// marsadcs writes its own output (std::cout, and own_stdout() for the C calls) to the real one.
#include <cstdio>

namespace marsadcs::app {

/// Done once by main: the real stdout to a private close-on-exec descriptor, std::cout onto it,
/// descriptor 1 onto stderr. Does nothing when stdout or stderr is closed (then own_stdout() is
/// stdout).
void separate_stdout();

/// Where marsadcs' own output goes (the real stdout).
std::FILE* own_stdout();

}  // namespace marsadcs::app
