// tinyobjloader's implementation, built with the fuzzer's coverage instrumentation.
#define TINYOBJLOADER_IMPLEMENTATION
#include <tiny_obj_loader.h>
