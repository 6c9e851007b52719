// tracer_pch.h and GoogleTest, for the test executables.
#pragma once

#include "tracer_pch.h"

#include <gtest/gtest.h>
