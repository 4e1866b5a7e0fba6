// The colours simulated people are drawn in when a scene does not say (both cameras): skin tones
// light to dark, clothing of varied hues (some close to skin, the hard case), hair seen from above.
#pragma once

#include <array>

namespace percept::scene {

// RGB, light to dark.
inline constexpr std::array<std::array<double, 3>, 5> kSkinTones = {{
    {232, 196, 172},
    {210, 160, 124},
    {184, 136, 96},
    {138, 92, 62},
    {92, 62, 44},
}};

// RGB.
inline constexpr std::array<std::array<int, 3>, 10> kClothingColours = {{
    {40, 70, 150},
    {170, 30, 40},
    {30, 120, 60},
    {200, 170, 60},
    {90, 90, 95},
    {230, 230, 225},
    {20, 20, 25},
    {200, 120, 80},
    {110, 60, 140},
    {60, 150, 170},
}};

// RGB: black, dark brown, brown, blond, grey.
inline constexpr std::array<std::array<int, 3>, 5> kHairColours = {{
    {22, 20, 20},
    {50, 34, 26},
    {105, 72, 44},
    {196, 170, 120},
    {168, 166, 160},
}};

}  // namespace percept::scene
