// Edge smoothing of a rendered image on the CPU (an FXAA-like filter): headless commands render
// single-sampled and smooth afterwards, because llvmpipe's 4x MSAA costs more than the whole
// frame's shading (about 40% of a contact sheet's CPU and 11 MiB).
#pragma once
#include "render/image.h"

namespace mar::render {

// Blends each pixel whose neighbourhood has a strong luma contrast with its two neighbours
// across the edge; flat areas are untouched.
void smoothEdges(Image& img);

}  // namespace mar::render
