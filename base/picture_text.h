// Text in pictures: the labels and legends turf draws into the images it
// writes (the study's Figure 5 captions, parity's heat-map legends), with a
// small built-in bitmap font so no font library is needed.
#pragma once

#include <array>
#include <string>

#include "base/float_image.h"

namespace turf {

// Text in pictures: a 5x7 font, each glyph in a 6x8 cell (a blank column and
// row after it), so a line is 6 x scale pixels per character, 8 x scale high.
// It draws digits, A-Z (lower case as upper case), space and - > < = ( ) , .
// : / % + _; any other character is drawn as a hollow box, so a missing
// glyph shows instead of vanishing.
constexpr int kGlyphAdvance = 6, kLineHeight = 8;
int labelWidth(const std::string& text, int scale = 1);
// Draws `text` with its top-left corner at (x, y) (top row first) into the
// first three channels of `img`, in `colour` (linear); pixels outside the
// image are skipped.
void drawLabel(FloatImage& img, int x, int y, const std::string& text, std::array<float, 3> colour,
               int scale = 1);
// Fills a rectangle's first three channels (clipped to the image).
void fillRect(FloatImage& img, int x, int y, int w, int h, std::array<float, 3> colour);

}  // namespace turf
