#!/bin/sh
# fixed_symbols.sh NM OBJECT [LIBM...] - the undefined symbols of OBJECT (a
# PANELCUT_FIXED build of panelcut.c), and a failure if any is floating point:
# a compiler soft-float helper (matched by pattern: __aeabi_f*, __aeabi_d*,
# __aeabi_*2f / *2d, __addsf3, __muldf3, __fixsfsi, __floatsisf,
# __extendsfdf2, __truncdfsf2, __eqsf2, __powisf2, ...), a libm function (a
# list of C99 <math.h> names with their f/l forms, plus every symbol the given
# LIBM archives or shared objects define), or a libc call that parses or
# formats floating types (strtod, atof, printf family). Used by
# `make check-fixed`. Exit status 1 when something was found.
set -u
nm=$1; obj=$2; shift 2
und=$("$nm" -u "$obj" | awk '{print $NF}' | sort -u) || { echo "fixed_symbols: $nm -u $obj failed"; exit 2; }
echo "undefined symbols of $obj: $(echo $und)"
softfp='^__aeabi_(f|d|cf|cd|[iu]?l?2[fd]$|ul2[fd]$)|^__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord)[sdtxh]f[23]$|^__fix(uns)?[sdtxh]f[sdt]i$|^__float(un)?[sdt]i[sdtxh]f$|^__(extend|trunc)[sdtxh]f[sdtxh]f2$|^__pow[sdtx]i2$|^__(mul|div)[sdtx]c3$'
c99m='acos asin atan atan2 cos sin tan acosh asinh atanh cosh sinh tanh exp exp2 expm1 frexp ilogb ldexp log log10 log1p log2 logb modf scalbn scalbln cbrt fabs hypot pow sqrt erf erfc lgamma tgamma ceil floor nearbyint rint lrint llrint round lround llround trunc fmod remainder remquo copysign nan nextafter nexttoward fdim fmax fmin fma sincos exp10 pow10 finite isinf isnan significand'
mathre=$(for f in $c99m; do printf '%s|%sf|%sl|' "$f" "$f" "$f"; done)
mathre="^(${mathre}strtod|strtof|strtold|atof|printf|fprintf|sprintf|snprintf|vprintf|vfprintf|vsprintf|vsnprintf|scanf|sscanf|fscanf)\$"
libm=
for L in "$@"; do
  [ -f "$L" ] || continue
  case "$L" in
    *.so*) libm="$libm $("$nm" -D --defined-only "$L" 2>/dev/null | awk 'NF>=3 && $2 ~ /^[TWiV]$/ {sub(/@.*/, "", $3); print $3}')" ;;
    *)     libm="$libm $("$nm" --defined-only "$L" 2>/dev/null | awk 'NF==3 && $2 ~ /^[TW]$/ {print $3}')" ;;
  esac
done
bad=
for s in $und; do
  if echo "$s" | grep -Eq "$softfp"; then bad="$bad $s(soft-float)"
  elif echo "$s" | grep -Eq "$mathre"; then bad="$bad $s(math)"
  elif [ -n "$libm" ] && printf '%s\n' $libm | grep -qx -- "$s"; then bad="$bad $s(libm)"
  fi
done
if [ -n "$bad" ]; then echo "FAIL floating point in $obj:$bad"; exit 1; fi
echo "ok   no soft-float helper, libm or floating-point libc symbol in $obj"
