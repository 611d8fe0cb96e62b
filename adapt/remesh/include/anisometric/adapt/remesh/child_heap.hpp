#pragma once
// A deterministic heap for the forked child that runs gmsh (isolated_call.hpp).
//
// Why: gmsh 4.8's meshGFaceBamg numbers the vertices it hands to BAMG by iterating
// std::set<MVertex*> (ordered by heap address), and BAMG's result depends on that order. A
// forked child inherits the parent's heap, whose free blocks and layout differ from run to run
// (string lengths such as the pid in a file name, thread timing, ASLR), so the same metric gave
// 1940, 1950 or 1956 triangles in the first pass of the reference case at 2000.
//
// What: after activate_child_heap(), the program's global operator new serves every block from
// one fresh anonymous mapping at a fixed address (0x200000000000, 64 GiB reserved, pages
// committed on use), bump-allocated, with last-in-first-out free lists per size class. The same
// sequence of new/delete then yields the same addresses in every run. Blocks allocated before
// activation go back to malloc/free. Activation does nothing (child_heap_active() stays false)
// without the mapping, under AddressSanitizer (whose own operator new is kept), and unless the
// program's dynamic symbols resolve operator new/delete to these (an executable linked with
// -rdynamic / ENABLE_EXPORTS, as the gmsh fix needs; not a Python module loaded RTLD_LOCAL,
// where a library could hand one of these blocks to the C library's free).
// Throws nothing; meant to be called once, in a single-threaded forked child.
namespace anisometric {

// Whether activate_child_heap() would take effect in this program.
bool child_heap_available();
void activate_child_heap();
bool child_heap_active();

}  // namespace anisometric
