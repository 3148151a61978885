#pragma once
// The simulation before the picture: on a software rasteriser the renderer's worker
// threads (Mesa llvmpipe's "llvmpipe-N") compete with the simulation thread for the same
// few cores, and the kernel shares a core equally between runnable threads. Lowering the
// workers' CPU priority (a higher nice value, which any process may do to its own threads)
// lets the simulation thread take the CPU it needs to keep real time; the frame rate gives
// way instead. Linux only; elsewhere nothing happens.
namespace scs::render {

// Adds `nice_increment` to the nice value of this process's software-rasteriser worker
// threads (those whose name starts with "llvmpipe"). Returns how many were changed. Call
// after the first GL context exists (the workers start with it).
int lower_rasteriser_thread_priority(int nice_increment);

}  // namespace scs::render
