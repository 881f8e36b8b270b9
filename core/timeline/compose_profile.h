// Where the latest fresh composition of this process spent its time, for `marionette bench`:
// clip generation (lanes in parallel) against composition (placing, blending, finishing).
// Statistics only: the latest composeFresh of any Composer wins.
#pragma once

namespace mar::timeline {

struct ComposeProfile {
    double generateWallMs = 0;  // from the start of lane generation until every lane is done
    double generateCpuMs = 0;   // CPU of the generating threads, summed over lanes
    double composeWallMs = 0;   // the rest of composeFresh, after generation
    double composeCpuMs = 0;    // its CPU (the calling thread, and a worker's for the finish's halves)
    int lanesGenerated = 0;     // lanes that generated at least one clip
};

ComposeProfile lastComposeProfile();

}  // namespace mar::timeline
