/* pct_json.h - a small, self-contained JSON reader for panelcut's tests and
   tools (header-only, every function static inline). Parses RFC 8259 JSON (objects,
   arrays, numbers, strings with escapes incl. \uXXXX, true/false/null) into a
   tree. Malformed input gives an error code and message, never a crash:
   every read is bounds-checked, nesting is capped at PCT_JSON_MAX_DEPTH and
   an allocation failure is reported as an error.

     pct_json root; char err[128];
     if (pct_json_parse(text, len, &root, err, sizeof err) != 0) fail(err);
     const pct_json *w = pct_json_get(&root, "width");
     double width = pct_json_num(w, -1);
     pct_json_free(&root);
*/
#ifndef PCT_JSON_H
#define PCT_JSON_H
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#ifndef PCT_JSON_MAX_DEPTH
#define PCT_JSON_MAX_DEPTH 256
#endif

typedef enum pct_jtype {
    PCT_JNULL = 0, PCT_JFALSE, PCT_JTRUE, PCT_JNUM, PCT_JSTR, PCT_JARR, PCT_JOBJ
} pct_jtype;

typedef struct pct_json {
    pct_jtype type;
    double num;               /* PCT_JNUM */
    char *str;                /* PCT_JSTR: NUL-terminated UTF-8 (len bytes) */
    int len;                  /* PCT_JSTR: bytes; PCT_JARR/PCT_JOBJ: items */
    struct pct_json *items;   /* PCT_JARR/PCT_JOBJ */
    char **keys;              /* PCT_JOBJ: key of each item */
} pct_json;

typedef struct pct_jparser {
    const char *s; size_t n, i;
    char *err; size_t errn;
    int failed;
} pct_jparser;

static inline void pct_json_free(pct_json *j)
{
    int k;
    if (!j) return;
    if (j->type == PCT_JARR || j->type == PCT_JOBJ) {
        for (k = 0; k < j->len; k++) {
            pct_json_free(&j->items[k]);
            if (j->keys) free(j->keys[k]);
        }
        free(j->items); free(j->keys);
    }
    free(j->str);
    memset(j, 0, sizeof *j);
}

static inline int pct_jfail(pct_jparser *p, const char *what)
{
    if (!p->failed) {
        p->failed = 1;
        if (p->err && p->errn) snprintf(p->err, p->errn, "json: %s at byte %lu", what, (unsigned long)p->i);
    }
    return -1;
}

static inline void pct_jws(pct_jparser *p)
{
    while (p->i < p->n && (p->s[p->i] == ' ' || p->s[p->i] == '\t' || p->s[p->i] == '\n' || p->s[p->i] == '\r')) p->i++;
}

static inline int pct_jhex(pct_jparser *p, unsigned *out)
{
    unsigned v = 0; int k;
    if (p->n - p->i < 4) return pct_jfail(p, "short \\u escape");
    for (k = 0; k < 4; k++) {
        char c = p->s[p->i++];
        v <<= 4;
        if (c >= '0' && c <= '9') v |= (unsigned)(c - '0');
        else if (c >= 'a' && c <= 'f') v |= (unsigned)(c - 'a' + 10);
        else if (c >= 'A' && c <= 'F') v |= (unsigned)(c - 'A' + 10);
        else return pct_jfail(p, "bad hex digit");
    }
    *out = v; return 0;
}

/* Parses a string at p->i (which is at the opening quote) into a malloc'd
   buffer. */
static inline int pct_jstring(pct_jparser *p, char **out, int *out_len)
{
    size_t cap = 16, len = 0;
    char *buf;
    if (p->i >= p->n || p->s[p->i] != '"') return pct_jfail(p, "expected string");
    p->i++;
    buf = (char *)malloc(cap);
    if (!buf) return pct_jfail(p, "out of memory");
    for (;;) {
        unsigned char c; unsigned cp = 0; int nb;
        if (p->i >= p->n) { free(buf); return pct_jfail(p, "unterminated string"); }
        c = (unsigned char)p->s[p->i++];
        if (c == '"') break;
        if (c < 0x20) { free(buf); return pct_jfail(p, "control character in string"); }
        if (len + 5 > cap) {
            char *nbuf;
            if (cap > (size_t)0x3fffffff) { free(buf); return pct_jfail(p, "string too long"); }
            nbuf = (char *)realloc(buf, cap * 2);
            if (!nbuf) { free(buf); return pct_jfail(p, "out of memory"); }
            buf = nbuf; cap *= 2;
        }
        if (c != '\\') { buf[len++] = (char)c; continue; }
        if (p->i >= p->n) { free(buf); return pct_jfail(p, "unterminated escape"); }
        c = (unsigned char)p->s[p->i++];
        switch (c) {
        case '"': buf[len++] = '"'; continue;
        case '\\': buf[len++] = '\\'; continue;
        case '/': buf[len++] = '/'; continue;
        case 'b': buf[len++] = '\b'; continue;
        case 'f': buf[len++] = '\f'; continue;
        case 'n': buf[len++] = '\n'; continue;
        case 'r': buf[len++] = '\r'; continue;
        case 't': buf[len++] = '\t'; continue;
        case 'u': break;
        default: free(buf); return pct_jfail(p, "bad escape");
        }
        if (pct_jhex(p, &cp)) { free(buf); return -1; }
        if (cp >= 0xD800 && cp <= 0xDBFF) {
            unsigned lo;
            if (p->n - p->i < 2 || p->s[p->i] != '\\' || p->s[p->i + 1] != 'u') { free(buf); return pct_jfail(p, "lone high surrogate"); }
            p->i += 2;
            if (pct_jhex(p, &lo)) { free(buf); return -1; }
            if (lo < 0xDC00 || lo > 0xDFFF) { free(buf); return pct_jfail(p, "bad low surrogate"); }
            cp = 0x10000 + ((cp - 0xD800) << 10) + (lo - 0xDC00);
        } else if (cp >= 0xDC00 && cp <= 0xDFFF) { free(buf); return pct_jfail(p, "lone low surrogate"); }
        nb = cp < 0x80 ? 1 : cp < 0x800 ? 2 : cp < 0x10000 ? 3 : 4;
        if (nb == 1) buf[len++] = (char)cp;
        else if (nb == 2) { buf[len++] = (char)(0xC0 | (cp >> 6)); buf[len++] = (char)(0x80 | (cp & 63)); }
        else if (nb == 3) { buf[len++] = (char)(0xE0 | (cp >> 12)); buf[len++] = (char)(0x80 | ((cp >> 6) & 63)); buf[len++] = (char)(0x80 | (cp & 63)); }
        else { buf[len++] = (char)(0xF0 | (cp >> 18)); buf[len++] = (char)(0x80 | ((cp >> 12) & 63)); buf[len++] = (char)(0x80 | ((cp >> 6) & 63)); buf[len++] = (char)(0x80 | (cp & 63)); }
    }
    buf[len] = 0;
    *out = buf; *out_len = (int)len;
    return 0;
}

static inline int pct_jnumber(pct_jparser *p, double *out)
{
    size_t st = p->i, k;
    char tmp[64], *heap = NULL, *b = tmp, *end = NULL;
    if (p->i < p->n && p->s[p->i] == '-') p->i++;
    if (p->i >= p->n) return pct_jfail(p, "bad number");
    if (p->s[p->i] == '0') p->i++;
    else if (p->s[p->i] >= '1' && p->s[p->i] <= '9') { while (p->i < p->n && p->s[p->i] >= '0' && p->s[p->i] <= '9') p->i++; }
    else return pct_jfail(p, "bad number");
    if (p->i < p->n && p->s[p->i] == '.') {
        p->i++;
        if (p->i >= p->n || p->s[p->i] < '0' || p->s[p->i] > '9') return pct_jfail(p, "bad fraction");
        while (p->i < p->n && p->s[p->i] >= '0' && p->s[p->i] <= '9') p->i++;
    }
    if (p->i < p->n && (p->s[p->i] == 'e' || p->s[p->i] == 'E')) {
        p->i++;
        if (p->i < p->n && (p->s[p->i] == '+' || p->s[p->i] == '-')) p->i++;
        if (p->i >= p->n || p->s[p->i] < '0' || p->s[p->i] > '9') return pct_jfail(p, "bad exponent");
        while (p->i < p->n && p->s[p->i] >= '0' && p->s[p->i] <= '9') p->i++;
    }
    k = p->i - st;
    if (k >= sizeof tmp) { heap = (char *)malloc(k + 1); if (!heap) return pct_jfail(p, "out of memory"); b = heap; }
    memcpy(b, p->s + st, k); b[k] = 0;
    *out = strtod(b, &end);
    free(heap);
    return 0;
}

static inline int pct_jvalue(pct_jparser *p, pct_json *v, int depth)
{
    memset(v, 0, sizeof *v);
    if (depth > PCT_JSON_MAX_DEPTH) return pct_jfail(p, "nesting too deep");
    pct_jws(p);
    if (p->i >= p->n) return pct_jfail(p, "unexpected end");
    switch (p->s[p->i]) {
    case '{': case '[': {
        int is_obj = p->s[p->i] == '{', cap = 0;
        char close = is_obj ? '}' : ']';
        v->type = is_obj ? PCT_JOBJ : PCT_JARR;
        p->i++;
        pct_jws(p);
        if (p->i < p->n && p->s[p->i] == close) { p->i++; return 0; }
        for (;;) {
            char *key = NULL; int klen;
            if (v->len == cap) {
                int ncap = cap ? cap * 2 : 4;
                pct_json *ni; char **nk = NULL;
                if (ncap > 0x1fffffff / (int)sizeof(pct_json)) return pct_jfail(p, "too many items");
                ni = (pct_json *)realloc(v->items, (size_t)ncap * sizeof *ni);
                if (!ni) return pct_jfail(p, "out of memory");
                v->items = ni;
                if (is_obj) {
                    nk = (char **)realloc(v->keys, (size_t)ncap * sizeof *nk);
                    if (!nk) return pct_jfail(p, "out of memory");
                    v->keys = nk;
                }
                cap = ncap;
            }
            if (is_obj) {
                pct_jws(p);
                if (pct_jstring(p, &key, &klen)) return -1;
                pct_jws(p);
                if (p->i >= p->n || p->s[p->i] != ':') { free(key); return pct_jfail(p, "expected ':'"); }
                p->i++;
                v->keys[v->len] = key;
            }
            /* count the item before parsing so a failure frees it */
            v->len++;
            if (pct_jvalue(p, &v->items[v->len - 1], depth + 1)) return -1;
            pct_jws(p);
            if (p->i >= p->n) return pct_jfail(p, "unexpected end in container");
            if (p->s[p->i] == ',') { p->i++; continue; }
            if (p->s[p->i] == close) { p->i++; return 0; }
            return pct_jfail(p, is_obj ? "expected ',' or '}'" : "expected ',' or ']'");
        }
    }
    case '"':
        v->type = PCT_JSTR;
        return pct_jstring(p, &v->str, &v->len);
    case 't':
        if (p->n - p->i >= 4 && !memcmp(p->s + p->i, "true", 4)) { p->i += 4; v->type = PCT_JTRUE; return 0; }
        return pct_jfail(p, "bad literal");
    case 'f':
        if (p->n - p->i >= 5 && !memcmp(p->s + p->i, "false", 5)) { p->i += 5; v->type = PCT_JFALSE; return 0; }
        return pct_jfail(p, "bad literal");
    case 'n':
        if (p->n - p->i >= 4 && !memcmp(p->s + p->i, "null", 4)) { p->i += 4; v->type = PCT_JNULL; return 0; }
        return pct_jfail(p, "bad literal");
    default:
        v->type = PCT_JNUM;
        return pct_jnumber(p, &v->num);
    }
}

/* Parses len bytes of text (need not be NUL-terminated). Returns 0 on success;
   on failure -1, *out is empty (PCT_JNULL) and err holds a message. */
static inline int pct_json_parse(const char *text, size_t len, pct_json *out, char *err, size_t errn)
{
    pct_jparser p;
    if (err && errn) err[0] = 0;
    if (!out) return -1;
    memset(out, 0, sizeof *out);
    memset(&p, 0, sizeof p);
    p.s = text; p.n = text ? len : 0; p.err = err; p.errn = errn;
    if (pct_jvalue(&p, out, 0) == 0) {
        pct_jws(&p);
        if (p.i == p.n) return 0;
        pct_jfail(&p, "trailing characters");
    }
    pct_json_free(out);
    return -1;
}

/* Reads and parses a whole file. */
static inline int pct_json_load_file(const char *path, pct_json *out, char *err, size_t errn)
{
    FILE *f; long sz; char *buf; size_t got; int r;
    if (out) memset(out, 0, sizeof *out);
    f = fopen(path, "rb");
    if (!f) { if (err && errn) snprintf(err, errn, "cannot open %.60s", path); return -1; }
    if (fseek(f, 0, SEEK_END) != 0 || (sz = ftell(f)) < 0 || fseek(f, 0, SEEK_SET) != 0) {
        fclose(f); if (err && errn) snprintf(err, errn, "cannot size %.60s", path); return -1;
    }
    buf = (char *)malloc((size_t)sz + 1);
    if (!buf) { fclose(f); if (err && errn) snprintf(err, errn, "out of memory"); return -1; }
    got = fread(buf, 1, (size_t)sz, f);
    fclose(f);
    buf[got] = 0;
    r = pct_json_parse(buf, got, out, err, errn);
    free(buf);
    return r;
}

/* Member of an object by key (first match); NULL if absent or not an object. */
static inline const pct_json *pct_json_get(const pct_json *obj, const char *key)
{
    int k;
    if (!obj || obj->type != PCT_JOBJ || !key) return NULL;
    for (k = 0; k < obj->len; k++) if (obj->keys[k] && !strcmp(obj->keys[k], key)) return &obj->items[k];
    return NULL;
}
/* Items of an array or object; -1 for anything else (or NULL). */
static inline int pct_json_len(const pct_json *a)
{
    if (!a || (a->type != PCT_JARR && a->type != PCT_JOBJ)) return -1;
    return a->len;
}
static inline const pct_json *pct_json_at(const pct_json *a, int i)
{
    if (!a || (a->type != PCT_JARR && a->type != PCT_JOBJ) || i < 0 || i >= a->len) return NULL;
    return &a->items[i];
}
static inline const char *pct_json_key(const pct_json *obj, int i)
{
    if (!obj || obj->type != PCT_JOBJ || i < 0 || i >= obj->len) return NULL;
    return obj->keys[i];
}
static inline int pct_json_is_num(const pct_json *j) { return j && j->type == PCT_JNUM; }
/* The number, or dflt when j is not a number. */
static inline double pct_json_num(const pct_json *j, double dflt) { return pct_json_is_num(j) ? j->num : dflt; }
/* The string, or NULL when j is not a string. */
static inline const char *pct_json_str(const pct_json *j) { return j && j->type == PCT_JSTR ? j->str : NULL; }
/* 1 for true, 0 for false, dflt otherwise. */
static inline int pct_json_bool(const pct_json *j, int dflt)
{ return !j ? dflt : j->type == PCT_JTRUE ? 1 : j->type == PCT_JFALSE ? 0 : dflt; }
/* [x, y] -> 0 and the values; -1 when j is not an array of two numbers. */
static inline int pct_json_point(const pct_json *j, double *x, double *y)
{
    if (pct_json_len(j) != 2 || j->type != PCT_JARR || !pct_json_is_num(&j->items[0]) || !pct_json_is_num(&j->items[1])) return -1;
    *x = j->items[0].num; *y = j->items[1].num;
    return 0;
}
#endif
