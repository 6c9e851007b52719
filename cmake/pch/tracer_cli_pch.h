// tracer_pch.h and CLI11 (header-only, parsed by every command's file), for
// the `tracer` executable.
#pragma once

#include "tracer_pch.h"

#include <CLI/CLI.hpp>
