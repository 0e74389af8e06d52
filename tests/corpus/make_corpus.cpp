// gloam_make_corpus DIR: writes the hostile-file corpus (tests/corpus/hostile.h) into DIR for
// the CLI tests (tests/corpus/run_corpus.cmake).
#include <cstdio>

#include "hostile.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: gloam_make_corpus DIR\n");
    return 2;
  }
  const int n = gloam_corpus::writeCorpus(argv[1]);
  std::printf("gloam_make_corpus: %d cases in %s\n", n, argv[1]);
  return n > 0 ? 0 : 1;
}
