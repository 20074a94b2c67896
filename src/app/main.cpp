#include <iostream>
#include "reemvs/core/version.hpp"
int main() { std::cout << "reemvs " << reemvs::kVersion << "\n"; return 0; }
