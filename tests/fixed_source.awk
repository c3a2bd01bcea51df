# fixed_source.awk - reads `cc -DPANELCUT_FIXED -E panelcut.c` and lists every
# line of panelcut.c / panelcut.h in it (file:line of the source, after macro
# expansion) with a float or double type, a floating literal or a <math.h>
# call. Used by `make check-fixed`; exit status 1 when any was found.
/^# [0-9]+ "/ { file = $3; gsub(/"/, "", file); line = $2; next }
{
    if (file ~ /(^|\/)panelcut\.[ch]$/) {
        s = $0
        gsub(/"([^"\\]|\\.)*"/, "\"\"", s)
        gsub(/'([^'\\]|\\.)*'/, "' '", s)
        if (s ~ /(^|[^A-Za-z0-9_])(float|double)([^A-Za-z0-9_]|$)/ ||
            s ~ /(^|[^A-Za-z0-9_.])([0-9]+\.[0-9]*|\.[0-9]+|[0-9]+[eE][-+]?[0-9]+)/ ||
            s ~ /(^|[^A-Za-z0-9_])(sqrt|floor|ceil|exp|log|sin|cos|tan|atan2?|fabs|pow|hypot|frexp|ldexp|round|lrint|fmod|modf)[fl]?[ \t]*\(/) {
            printf "%s:%d: %s\n", file, line, substr(s, 1, 160); n++
        }
    }
    line++
}
END {
    if (n) { printf "FAIL %d line(s) above use floating point in the PANELCUT_FIXED build\n", n; exit 1 }
    print "ok   no float/double type, floating literal or math call in panelcut.c/panelcut.h as PANELCUT_FIXED compiles them"
}
