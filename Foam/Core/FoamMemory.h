/**
 * @file FoamMemory.h
 * @brief Giving the heap's free memory back to the system.
 */
#ifndef FoamMemory_h
#define FoamMemory_h

namespace foam
{
/**
 * Returns the heap's free pages to the system (glibc's malloc_trim; elsewhere nothing). Reading
 * a large file leaves most of the memory it used free inside the heap and still resident (the
 * foam command takes every block from the heap, foam.cxx, and glibc keeps what is freed inside
 * it): measured on a 1,000,000-cell frame of 800 MB, 2.2 GB resident after the reading, 0.29 GB
 * after this call.
 */
void ReturnFreeMemory();
} // namespace foam

#endif
