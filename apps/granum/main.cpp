// The granum command line; filled in by the program work.
#include <cstdio>
int main() { std::puts("granum " GRANUM_VERSION); return 0; }
