#include <stdio.h>
#include <string.h>
#include <GL/glut.h>
#include <Cg/cg.h>
#include <Cg/cgGL.h>
static void dump_states(CGstate s, const char *kind) {
  for (; s; s = cgGetNextState(s)) {
    int n = cgGetNumStateEnumerants(s);
    printf("%s\t%s\t%s\t%d\t", kind, cgGetStateName(s), cgGetTypeString(cgGetStateType(s)), n);
    for (int i = 0; i < n; i++) { int v; const char *e = cgGetStateEnumerant(s, i, &v); printf("%s=%d,", e, v); }
    printf("\n");
  }
}
int main(int argc, char **argv) {
  glutInit(&argc, argv);
  glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
  glutCreateWindow("probe");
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
    if (!fx) { const char *l = cgGetLastListing(ctx); printf("FILE\t%s\tfail\t%s\n", argv[a], l ? l : ""); continue; }
    printf("FILE\t%s\tok\n", argv[a]);
    for (CGtechnique t = cgGetFirstTechnique(fx); t; t = cgGetNextTechnique(t)) {
      CGbool ok = cgValidateTechnique(t);
      const char *l = cgGetLastListing(ctx);
      printf("TECH\t%s\t%s\t%s\n", cgGetTechniqueName(t), ok ? "valid" : "invalid", (!ok && l) ? l : "");
    }
    cgDestroyEffect(fx);
  }
  return 0;
}
