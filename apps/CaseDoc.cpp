// sphfsi-case-doc: prints the case-file reference generated from the case
// schema. Regenerate the page with
//   build/apps/sphfsi-case-doc > docs/case-files.md
#include <fsi/CaseSchema.hpp>
#include <iostream>

int main() {
  std::cout << fsi::schema::markdown();
  return 0;
}
