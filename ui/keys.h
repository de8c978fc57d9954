#pragma once

// key indices into ImGuiIO::KeysDown. imgui 1.86 leaves the numbering to the backend; the glfw
// backend uses glfw key codes, so the headless driver uses the same codes and the studio reads
// keys the same way in both modes.
namespace pushtamp::ui::keys {

inline constexpr int kSpace = 32;
inline constexpr int kA = 65;  // letters are their upper-case ascii code
inline constexpr int kC = 67;
inline constexpr int kR = 82;
inline constexpr int kS = 83;
inline constexpr int kV = 86;
inline constexpr int kX = 88;
inline constexpr int kY = 89;
inline constexpr int kZ = 90;
inline constexpr int kEscape = 256;
inline constexpr int kEnter = 257;
inline constexpr int kTab = 258;
inline constexpr int kBackspace = 259;
inline constexpr int kInsert = 260;
inline constexpr int kDelete = 261;
inline constexpr int kRight = 262;
inline constexpr int kLeft = 263;
inline constexpr int kDown = 264;
inline constexpr int kUp = 265;
inline constexpr int kPageUp = 266;
inline constexpr int kPageDown = 267;
inline constexpr int kHome = 268;
inline constexpr int kEnd = 269;
inline constexpr int kKeypadEnter = 335;
inline constexpr int kLeftCtrl = 341;

// "space", "left", "r", "ctrl+s", ...: the key index, or -1 for an unknown name.
// *ctrl is set when the name carries a "ctrl+" prefix.
int KeyFromName(const char* name, bool* ctrl);

}  // namespace pushtamp::ui::keys
