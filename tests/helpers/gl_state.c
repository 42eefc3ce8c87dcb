/* Prints OpenGL's fixed-function matrices, and (with -DWITH_CG) what the real Cg runtime's
 * cgGLSetStateMatrixParameter hands an arbvp1 program, for cgpy's state tests.
 *
 * usage: gl_state W H FOV NEAR FAR EYEX EYEY EYEZ ROTY ROTX
 * output: lines "NAME v0 ... v15"; GL matrices column-major as glGetFloatv gives them,
 * Cg matrices row-major as cgGLGetMatrixParameterfr gives them (row i = Cg's M[i]).
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/glut.h>
#include <GL/glu.h>
#ifdef WITH_CG
#include <Cg/cg.h>
#include <Cg/cgGL.h>
#endif

static void print_matrix(const char *name, const float *m)
{
    int i;
    printf("%s", name);
    for (i = 0; i < 16; i++)
        printf(" %.9g", m[i]);
    printf("\n");
}

int main(int argc, char **argv)
{
    float m[16];
    double w, h, fov, znear, zfar, ex, ey, ez, ry, rx;
    if (argc != 11) {
        fprintf(stderr, "usage: gl_state W H FOV NEAR FAR EYEX EYEY EYEZ ROTY ROTX\n");
        return 2;
    }
    w = atof(argv[1]); h = atof(argv[2]); fov = atof(argv[3]);
    znear = atof(argv[4]); zfar = atof(argv[5]);
    ex = atof(argv[6]); ey = atof(argv[7]); ez = atof(argv[8]);
    ry = atof(argv[9]); rx = atof(argv[10]);

    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(64, 64);
    glutCreateWindow("gl_state");

    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(fov, w / h, znear, zfar);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    gluLookAt(ex, ey, ez, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0);
    glRotatef((GLfloat)ry, 0.0f, 1.0f, 0.0f);
    glRotatef((GLfloat)rx, 1.0f, 0.0f, 0.0f);
    glMatrixMode(GL_TEXTURE);
    glLoadIdentity();
    glTranslatef(0.25f, 0.5f, 0.0f);
    glScalef(2.0f, 3.0f, 1.0f);

    glGetFloatv(GL_PROJECTION_MATRIX, m);
    print_matrix("GL_PROJECTION", m);
    glGetFloatv(GL_MODELVIEW_MATRIX, m);
    print_matrix("GL_MODELVIEW", m);
    glGetFloatv(GL_TEXTURE_MATRIX, m);
    print_matrix("GL_TEXTURE", m);

#ifdef WITH_CG
    {
        static const char *src =
            "void main(float4 p : POSITION, uniform float4x4 A, out float4 o : POSITION)"
            "{ o = mul(A, p); }";
        static const struct { const char *name; CGGLenum value; } mats[] = {
            {"MODELVIEW", CG_GL_MODELVIEW_MATRIX},
            {"PROJECTION", CG_GL_PROJECTION_MATRIX},
            {"TEXTURE", CG_GL_TEXTURE_MATRIX},
            {"MODELVIEW_PROJECTION", CG_GL_MODELVIEW_PROJECTION_MATRIX},
        };
        static const struct { const char *name; CGGLenum value; } xforms[] = {
            {"IDENTITY", CG_GL_MATRIX_IDENTITY},
            {"TRANSPOSE", CG_GL_MATRIX_TRANSPOSE},
            {"INVERSE", CG_GL_MATRIX_INVERSE},
            {"INVERSE_TRANSPOSE", CG_GL_MATRIX_INVERSE_TRANSPOSE},
        };
        CGcontext ctx = cgCreateContext();
        CGprogram prog = cgCreateProgram(ctx, CG_SOURCE, src, CG_PROFILE_ARBVP1, "main", NULL);
        CGparameter A;
        unsigned i, j;
        char name[80];
        if (!prog) {
            fprintf(stderr, "cg: %s\n", cgGetErrorString(cgGetError()));
            return 3;
        }
        cgGLLoadProgram(prog);
        cgGLBindProgram(prog);
        cgGLEnableProfile(CG_PROFILE_ARBVP1);
        A = cgGetNamedParameter(prog, "A");
        for (i = 0; i < 4; i++)
            for (j = 0; j < 4; j++) {
                cgGLSetStateMatrixParameter(A, mats[i].value, xforms[j].value);
                cgGLGetMatrixParameterfr(A, m);
                snprintf(name, sizeof name, "CG_%s:%s", mats[i].name, xforms[j].name);
                print_matrix(name, m);
            }
        if (cgGetError() != CG_NO_ERROR)
            return 4;
    }
#endif
    return 0;
}
