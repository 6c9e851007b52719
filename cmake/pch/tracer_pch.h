// The third-party and standard headers most translation units of the tree
// include, compiled once per kind of target (cmake/TracerPch.cmake) instead
// of once per file: nlohmann/json and Eigen dominate the build's time.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <string_view>
#include <utility>
#include <variant>
#include <vector>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <nlohmann/json.hpp>
