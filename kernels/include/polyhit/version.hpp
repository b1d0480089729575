#pragma once
namespace polyhit {
inline constexpr const char* version = "0.1.0";
}
