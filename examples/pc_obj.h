/* pc_obj.h - a tiny Wavefront OBJ reader for panelcut's tools and tests
   (header-only, every function static inline). Reads `v x y z` and
   `f a b c ...` lines (1-based or negative indices, `a/b/c` forms accepted:
   only the vertex index is used; polygons are fanned into triangles);
   everything else is ignored. Vertices become pc_real (mm, as stored).

     pc_obj o;
     if (pc_obj_load("body.obj", &o) != 0) fail();
     pc_body_girth(o.verts, o.nv, o.tris, o.nt, PC_RI(1000), NULL, &slice);
     pc_obj_free(&o);
*/
#ifndef PC_OBJ_H
#define PC_OBJ_H
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "panelcut.h"

typedef struct pc_obj { pc_real *verts; int nv; int32_t *tris; int nt; } pc_obj;

static inline void pc_obj_free(pc_obj *o)
{ if (o) { free(o->verts); free(o->tris); memset(o, 0, sizeof *o); } }

static inline pc_real pc_obj_real(double v)
{
#ifdef PANELCUT_FIXED
    double r = v * 65536.0;
    if (r > 2147483647.0) r = 2147483647.0;
    if (r < -2147483648.0) r = -2147483648.0;
    return (pc_real)(r < 0 ? r - 0.5 : r + 0.5);
#else
    return (pc_real)v;
#endif
}

/* 0 on success, -1 on a read/parse/memory failure (o left empty). */
static inline int pc_obj_load(const char *path, pc_obj *o)
{
    FILE *f = fopen(path, "rb");
    char line[4096];
    int cap_v = 0, cap_t = 0;
    memset(o, 0, sizeof *o);
    if (!f) return -1;
    while (fgets(line, sizeof line, f)) {
        char *s = line;
        while (*s == ' ' || *s == '\t') s++;
        if (s[0] == 'v' && (s[1] == ' ' || s[1] == '\t')) {
            double x, y, z;
            if (sscanf(s + 2, "%lf %lf %lf", &x, &y, &z) != 3) goto fail;
            if (o->nv == cap_v) {
                pc_real *nvp;
                cap_v = cap_v ? 2 * cap_v : 4096;
                nvp = (pc_real *)realloc(o->verts, (size_t)cap_v * 3 * sizeof *nvp);
                if (!nvp) goto fail;
                o->verts = nvp;
            }
            o->verts[3 * o->nv] = pc_obj_real(x);
            o->verts[3 * o->nv + 1] = pc_obj_real(y);
            o->verts[3 * o->nv + 2] = pc_obj_real(z);
            o->nv++;
        } else if (s[0] == 'f' && (s[1] == ' ' || s[1] == '\t')) {
            long idx[64];
            int k = 0, j;
            char *p = s + 2, *end;
            while (k < 64) {
                long v;
                while (*p == ' ' || *p == '\t') p++;
                if (!*p || *p == '\n' || *p == '\r') break;
                v = strtol(p, &end, 10);
                if (end == p) goto fail;
                if (v < 0) v = o->nv + v; else v = v - 1;
                if (v < 0 || v >= o->nv) goto fail;
                idx[k++] = v;
                p = end;
                while (*p && *p != ' ' && *p != '\t' && *p != '\n' && *p != '\r') p++;
            }
            if (k < 3) goto fail;
            for (j = 1; j + 1 < k; j++) {
                if (o->nt == cap_t) {
                    int32_t *ntp;
                    cap_t = cap_t ? 2 * cap_t : 8192;
                    ntp = (int32_t *)realloc(o->tris, (size_t)cap_t * 3 * sizeof *ntp);
                    if (!ntp) goto fail;
                    o->tris = ntp;
                }
                o->tris[3 * o->nt] = (int32_t)idx[0];
                o->tris[3 * o->nt + 1] = (int32_t)idx[j];
                o->tris[3 * o->nt + 2] = (int32_t)idx[j + 1];
                o->nt++;
            }
        }
    }
    fclose(f);
    return o->nv > 0 && o->nt > 0 ? 0 : (pc_obj_free(o), -1);
fail:
    fclose(f);
    pc_obj_free(o);
    return -1;
}
#endif
