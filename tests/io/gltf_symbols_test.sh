#!/usr/bin/env bash
# tinygltf is compiled into core/io/gltf_tinygltf.cpp with hidden visibility because libdraco
# exports its own, older copy (another tinygltf::Model layout). Checks each binary: no tinygltf
# or nlohmann symbol in its dynamic symbol table (nothing to bind to libdraco's copy, nothing
# libdraco could bind to), every tinygltf one in its symbol table local or hidden, and no link
# to Debian's libtinygltf.so. (A test may use nlohmann json itself, with default visibility.)
# Usage: gltf_symbols_test.sh BINARY...
set -uo pipefail
failures=0
for b in "$@"; do
  dyn=$(readelf --dyn-syms --wide "$b" | c++filt | grep -cE 'tinygltf|nlohmann')
  visible=$(readelf -s --wide "$b" | c++filt | grep -E 'tinygltf::' | awk '$5 != "LOCAL" && $6 != "HIDDEN"' | wc -l)
  total=$(readelf -s --wide "$b" | c++filt | grep -cE 'tinygltf::')
  needed=$(readelf -d "$b" | grep -c 'libtinygltf')
  if [[ $dyn -ne 0 || $visible -ne 0 || $needed -ne 0 || $total -eq 0 ]]; then
    echo "FAIL: $b: $dyn dynamic tinygltf/nlohmann symbols, $visible visible tinygltf ones, libtinygltf NEEDED $needed, $total tinygltf symbols in all"
    readelf --dyn-syms --wide "$b" | c++filt | grep -E 'tinygltf|nlohmann' | head -5
    failures=$((failures + 1))
  else
    echo "ok:   $(basename "$b"): $total tinygltf symbols, all local or hidden, none dynamic"
  fi
done
exit $((failures != 0))
