// gloam_make_corpus DIR: writes the hostile-file corpus (tests/corpus/hostile.h) into DIR for
// the CLI tests (tests/corpus/run_corpus.cmake).
// gloam_make_corpus --animated FILE: writes the animated test file (animatedGltf) instead.
#include <cstdio>
#include <cstring>
#include <fstream>

#include "hostile.h"

int main(int argc, char** argv) {
  if (argc == 3 && std::strcmp(argv[1], "--animated") == 0) {
    std::ofstream(argv[2], std::ios::binary) << gloam_corpus::animatedGltf();
    return std::ifstream(argv[2]).good() ? 0 : 1;
  }
  if (argc != 2) {
    std::fprintf(stderr, "usage: gloam_make_corpus DIR | --animated FILE\n");
    return 2;
  }
  const int n = gloam_corpus::writeCorpus(argv[1]);
  std::printf("gloam_make_corpus: %d cases in %s\n", n, argv[1]);
  return n > 0 ? 0 : 1;
}
