# fixed_stack.awk - call graph and stack depth of one object, from GCC's
# -fcallgraph-info=su output (a .ci file, VCG text). Used by `make check-fixed`.
#
#   awk -v roots="pc_a pc_b ..." -f tests/fixed_stack.awk FILE.ci
#
# Prints: any frame that is not "static" (dynamic = VLA/alloca, bounded), any
# call cycle (recursion; a cycle through the "Indirect Call Placeholder" is not
# seen here: callbacks are the caller's), the largest frames, and for each root
# (the public functions) the deepest stack along its call tree: the sum of the
# frames on the worst path. Library and compiler helpers (memcpy, qsort,
# __aeabi_*) and indirect calls (allocator, progress and write callbacks,
# qsort's comparator) count 0 bytes here. Exit status 1 on a non-static
# frame or a call cycle.
function base(t) { sub(/^.*:/, "", t); return t }
function field(s, key,    i, r) {
    i = index(s, key ": \""); if (!i) return ""
    r = substr(s, i + length(key) + 3); sub(/".*$/, "", r); return r
}
function depth(f,    k, e, d, best, bpath) {
    if (f in done) return memo[f]
    if (f in onstack) {
        if (!(f in cyc)) { cyc[f] = 1; ncyc++; printf "recursion: a call cycle through %s (%s)\n", f, where[f] }
        return 0
    }
    onstack[f] = 1; best = 0; bpath = ""
    for (k = 1; k <= nout[f]; k++) {
        e = out[f, k]; d = depth(e)
        if (d > best) { best = d; bpath = e }
    }
    delete onstack[f]
    done[f] = 1; memo[f] = frame[f] + best; next_on[f] = bpath
    return memo[f]
}
/^node:/ {
    t = base(field($0, "title")); lab = field($0, "label")
    if (match(lab, /[0-9]+ bytes \([a-z,]+\)/)) {
        s = substr(lab, RSTART, RLENGTH); split(s, a, " ")
        frame[t] = a[1] + 0; q = a[3]; gsub(/[()]/, "", q); kind[t] = q
        loc = lab; sub(/^[^\\]*\\n/, "", loc); sub(/\\n.*$/, "", loc); where[t] = loc
        nodes[t] = 1
    } else if (!(t in frame)) { frame[t] = 0; kind[t] = "external" }
    next
}
/^edge:/ {
    s = base(field($0, "sourcename")); d = base(field($0, "targetname"))
    if (!((s, d) in seen)) { seen[s, d] = 1; out[s, ++nout[s]] = d }
    next
}
END {
    bad = 0
    for (t in nodes) if (kind[t] != "static") {
        printf "non-static frame: %s (%s) %d bytes %s\n", t, where[t], frame[t], kind[t]; bad = 1
    }
    ncyc = 0
    for (t in nodes) depth(t)
    if (!ncyc) print "recursion: none (no call cycle among the object's functions)"
    else bad = 1
    n = split(roots, r, " "); worst = 0; wroot = ""
    for (i = 1; i <= n; i++) {
        if (!(r[i] in nodes)) continue
        d = depth(r[i])
        path = r[i]; f = next_on[r[i]]; m = 0
        while (f != "" && m < 40) { path = path " > " f; f = next_on[f]; m++ }
        printf "stack %6d bytes  %s\n", d, path
        if (d > worst) { worst = d; wroot = r[i] }
    }
    if (wroot != "") printf "deepest stack of a public call: %d bytes (%s), callbacks and library calls not included\n", worst, wroot
    exit bad
}
