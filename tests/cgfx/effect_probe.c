/* What NVIDIA's Cg runtime (libCg, libCgGL) says of CgFX effects: tests/cgfx/runtime.py builds
 * and runs it under xvfb-run.  cgpy does not depend on it; it records facts for the tests.
 *
 * usage: effect_probe -states              the states cgGLRegisterStates registers, one a line:
 *                                          state|sampler NAME TYPE N ENUM=VALUE,...
 *        effect_probe FILE.cgfx ...        per file: FILE PATH ok|fail LISTING, then for each
 *                                          technique: TECH NAME valid|invalid LISTING
 * Fields are tab-separated; a listing's line breaks are written as " | ".
 */
#include <stdio.h>
#include <string.h>
#include <GL/glut.h>
#include <Cg/cg.h>
#include <Cg/cgGL.h>

static void print_listing(const char *text) {
  for (const char *c = text ? text : ""; *c; c++) {
    if (*c == '\n') {
      if (c[1]) fputs(" | ", stdout);
    } else if (*c != '\t' && *c != '\r') {
      putchar(*c);
    }
  }
  putchar('\n');
}

static void dump_states(CGstate s, const char *kind) {
  for (; s; s = cgGetNextState(s)) {
    int n = cgGetNumStateEnumerants(s);
    printf("%s\t%s\t%s\t%d\t", kind, cgGetStateName(s), cgGetTypeString(cgGetStateType(s)), n);
    for (int i = 0; i < n; i++) {
      int v;
      const char *e = cgGetStateEnumerant(s, i, &v);
      printf("%s=%d,", e, v);
    }
    printf("\n");
  }
}

int main(int argc, char **argv) {
  glutInit(&argc, argv);
  glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
  glutCreateWindow("effect_probe"); /* cgValidateTechnique asks the GL for its profiles */
  CGcontext ctx = cgCreateContext();
  cgGLRegisterStates(ctx);
  cgGLSetManageTextureParameters(ctx, CG_TRUE);
  if (argc > 1 && !strcmp(argv[1], "-states")) {
    dump_states(cgGetFirstState(ctx), "state");
    dump_states(cgGetFirstSamplerState(ctx), "sampler");
    return 0;
  }
  for (int a = 1; a < argc; a++) {
    CGeffect fx = cgCreateEffectFromFile(ctx, argv[a], NULL);
    if (!fx) {
      printf("FILE\t%s\tfail\t", argv[a]);
      print_listing(cgGetLastListing(ctx));
      continue;
    }
    printf("FILE\t%s\tok\t\n", argv[a]);
    for (CGtechnique t = cgGetFirstTechnique(fx); t; t = cgGetNextTechnique(t)) {
      CGbool ok = cgValidateTechnique(t);
      const char *name = cgGetTechniqueName(t);
      printf("TECH\t%s\t%s\t", name ? name : "", ok ? "valid" : "invalid");
      print_listing(ok ? "" : cgGetLastListing(ctx));
    }
    cgDestroyEffect(fx);
  }
  return 0;
}
