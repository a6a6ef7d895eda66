// rheoshape-cli: headless runner (issue 2). Being built.
#include "rheoshape/version.h"
#include <cstdio>
int main() { std::printf("rheoshape-cli %s\n", rheo::kVersion); return 2; }
