#pragma once
// The C library allocator's settings for a run whose memory is planned (call first in
// main, before any thread starts).
namespace wt {

// glibc gives a thread that finds the arena it uses locked another one, up to 8 per
// core, and each arena keeps the bytes freed into it for its own threads: how many a run
// makes depends on timing, so its resident set did too. Two arenas: the peak RSS of a
// 500-frame fixed run at 160x120 under load spread over 22.6-22.8 MB in 6 runs, against
// 22.9-23.9 MB with glibc's default; the README command's frames 100-149 took the same
// time (19.3-19.5 s against 19.3-19.7 s) at 190 MB instead of 209. Elsewhere: nothing.
void configure_allocator();

}  // namespace wt
