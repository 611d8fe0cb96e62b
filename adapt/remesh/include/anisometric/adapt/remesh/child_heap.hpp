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
// activation go back to malloc/free. Without the mapping (or under AddressSanitizer, whose own
// operator new is kept) activation does nothing and child_heap_active() is false.
// Throws nothing; meant to be called once, in a single-threaded forked child.
namespace anisometric {

void activate_child_heap();
bool child_heap_active();

}  // namespace anisometric
