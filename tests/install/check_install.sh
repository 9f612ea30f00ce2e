#!/usr/bin/env bash
# The install test (ctest -L install):
#  1. cmake --install of the build into a fresh prefix;
#  2. a fresh out-of-tree CMake project (examples/: find_package(sphfsi
#     CONFIG), the C, C++ and Fortran examples, and a Fortran program
#     checking the error statuses) and a pkg-config Makefile project (the C
#     example) build against it;
#  3. the installed libraries export nothing outside the API (nm);
#  4. the three examples run the spring plate coupled; the C and Fortran
#     histories are the C++ one byte for byte, and the C++ one follows the
#     installed `sphfsi run` of the same problem with the plate as its own
#     rigid body within 1 % (compare_heave.py).
# usage: check_install.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail
build=$1 src=$2 work=$3
rm -rf "$work" && mkdir -p "$work"
prefix=$work/prefix
step() { echo "== $*"; }

step "install into $prefix"
cmake --install "$build" --prefix "$prefix" > "$work/install.log"
libdir=$(dirname "$(find "$prefix" -name 'libsphfsi_fsi.so' | head -1)")
test -f "$prefix/include/fsi/Participant.hpp" -a -f "$prefix/include/fsi/fsi.h" -a -x "$prefix/bin/sphfsi"
# Only the API's headers: no PETSc, VTK, Eigen or toml++ include in them.
if grep -lE '#include *<(petsc|vtk|Eigen|toml)' -r "$prefix/include"; then
  echo "FAIL: an installed header includes a private dependency"; exit 1
fi
# The test hooks (SPHFSI_FAULT_*) are not part of the installed API, and
# every installed header compiles on its own.
if grep -lr "SPHFSI_FAULT\|detail/FaultHooks" "$prefix/include"; then
  echo "FAIL: an installed header holds a test hook"; exit 1
fi
for h in $(cd "$prefix/include" && find . -name '*.hpp'); do
  echo "#include <${h#./}>" | c++ -std=c++20 -fsyntax-only -x c++ -I"$prefix/include" - \
    || { echo "FAIL: $h does not compile on its own"; exit 1; }
done

step "CMake project: the examples, and the Fortran error checks"
cp -r "$src/examples" "$work/examples"
cp "$src/tests/install/fortran_errors.f90" "$work/examples/"
cat >> "$work/examples/CMakeLists.txt" <<'CMAKE'
add_executable(fortran_errors fortran_errors.f90 ${sphfsi_FORTRAN_MODULE_SOURCE})
target_link_libraries(fortran_errors PRIVATE sphfsi::fsi)
CMAKE
cmake -S "$work/examples" -B "$work/ex" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
  > "$work/ex-configure.log" || { cat "$work/ex-configure.log"; exit 1; }
cmake --build "$work/ex" -j2 > "$work/ex-build.log" 2>&1 || { cat "$work/ex-build.log"; exit 1; }
if grep -q "warning" "$work/ex-build.log"; then cat "$work/ex-build.log"; echo "FAIL: warnings"; exit 1; fi

step "pkg-config Makefile project"
PKG_CONFIG_PATH=$libdir/pkgconfig make -C "$work/examples" spring_plate_c_pc > "$work/make.log" \
  || { cat "$work/make.log"; exit 1; }
test -x "$work/examples/spring_plate_c_pc"
# (ldd's output taken whole first: `ldd | grep -q` fails under pipefail
# when grep's early exit leaves ldd a SIGPIPE.)
deps=$(ldd "$work/examples/spring_plate_c_pc")
grep -q "$libdir/libsphfsi_fsi.so" <<< "$deps" \
  || grep -q libsphfsi_sph <<< "$(LD_LIBRARY_PATH=$libdir ldd "$work/examples/spring_plate_c_pc")"

step "exported symbols"
bad=0
for lib in "$libdir"/libsphfsi_sph.so "$libdir"/libsphfsi_fsi.so; do
  n=$(nm -D --defined-only "$lib" | wc -l)
  outside=$(nm -DC --defined-only "$lib" | cut -d' ' -f3- \
    | grep -vE '^(sph::|fsi::Participant::|fsi::initialize\(|fsi::insertOptions\(|fsi_)' \
    | grep -vE '^(typeinfo for|typeinfo name for|vtable for) (sph::|fsi::Error$)' \
    | grep -vE '^[^(]* sph::' || true)
  echo "$(basename "$lib"): $n symbols exported"
  if [ -n "$outside" ]; then echo "FAIL: outside the API namespaces:"; echo "$outside" | head -20; bad=1; fi
done
[ $bad -eq 0 ]

step "Fortran error statuses"
(cd "$work" && "$work/ex/fortran_errors" "$src/examples/spring_plate.toml")

step "the examples run coupled"
export OMP_NUM_THREADS=2
for lang in cpp c fortran; do
  (cd "$work" && "$work/ex/spring_plate_$lang" "$src/examples/spring_plate.toml" "$work/$lang.csv" \
     "$work/frames_$lang" > "$work/$lang.log") || { cat "$work/$lang.log"; exit 1; }
  tail -1 "$work/$lang.log"
done
LD_LIBRARY_PATH=$libdir "$work/examples/spring_plate_c_pc" "$src/examples/spring_plate.toml" \
  "$work/c_pc.csv" "$work/frames_c_pc" > "$work/c_pc.log"
for f in c fortran c_pc; do
  cmp "$work/cpp.csv" "$work/$f.csv" || { echo "FAIL: $f.csv differs from cpp.csv"; exit 1; }
  echo "$f.csv: identical to cpp.csv ($(wc -l < "$work/cpp.csv") rows)"
done
test -f "$work/frames_cpp/spring_plate.pvd"

step "the same problem by sphfsi itself (the plate as a [[body]])"
"$prefix/bin/sphfsi" run -t 2 -o "$work/body" "$src/examples/spring_plate_body.toml" > "$work/body.log"
/usr/bin/python3 "$src/tests/install/compare_heave.py" "$work/body/loads/plate_motion.csv" \
  "$work/cpp.csv" 0.01
