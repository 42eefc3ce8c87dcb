/* Captures freeglut's glutSolidTeapot(SIZE) for cgpy's teapot test.
 *
 * usage: teapot_capture SIZE
 * Two records, one per line:
 *   "ARRAYS n" then n lines "x y z nx ny nz s t": the vertex, normal and texture-coordinate
 *     arrays freeglut handed OpenGL (read back with glGetPointerv after the draw; freeglut's
 *     GL 1.1 path leaves the pointers set);
 *   "TRIANGLES m" then m lines of 3 x (x y z s t): every triangle as OpenGL drew it, captured
 *     in GL_FEEDBACK mode under glOrtho(-4, 4, -4, 4, -4, 4) and mapped back to object space.
 */
#include <stdio.h>
#include <stdlib.h>
#include <GL/freeglut.h>

#define FEEDBACK_FLOATS (1 << 20)
#define N_VERTICES (8 * 8 * 32) /* GLUT_SOLID_N_SUBDIV^2 x 32 patches */

static GLfloat feedback[FEEDBACK_FLOATS];

int main(int argc, char **argv)
{
    double size;
    GLint used, i;
    GLvoid *vp = NULL, *np = NULL, *tp = NULL;
    int k, v, triangles = 0;

    if (argc != 2) {
        fprintf(stderr, "usage: teapot_capture SIZE\n");
        return 2;
    }
    size = atof(argv[1]);
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGBA | GLUT_DEPTH);
    glutInitWindowSize(64, 64);
    glutCreateWindow("teapot_capture");

    glViewport(0, 0, 2, 2);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(-4.0, 4.0, -4.0, 4.0, -4.0, 4.0);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_CULL_FACE);

    glFeedbackBuffer(FEEDBACK_FLOATS, GL_3D_COLOR_TEXTURE, feedback);
    glRenderMode(GL_FEEDBACK);
    glutSolidTeapot(size);
    used = glRenderMode(GL_RENDER);
    if (used < 0) {
        fprintf(stderr, "feedback buffer overflow\n");
        return 3;
    }

    glGetPointerv(GL_VERTEX_ARRAY_POINTER, &vp);
    glGetPointerv(GL_NORMAL_ARRAY_POINTER, &np);
    glGetPointerv(GL_TEXTURE_COORD_ARRAY_POINTER, &tp);
    if (!vp || !np || !tp) {
        fprintf(stderr, "freeglut left no vertex array pointers\n");
        return 4;
    }
    printf("ARRAYS %d\n", N_VERTICES);
    for (k = 0; k < N_VERTICES; k++) {
        const GLfloat *p = (const GLfloat *)vp + 3 * k;
        const GLfloat *n = (const GLfloat *)np + 3 * k;
        const GLfloat *t = (const GLfloat *)tp + 2 * k;
        printf("%.9g %.9g %.9g %.9g %.9g %.9g %.9g %.9g\n",
               p[0], p[1], p[2], n[0], n[1], n[2], t[0], t[1]);
    }

    for (i = 0; i < used;) {
        if ((GLint)feedback[i] == GL_POLYGON_TOKEN) {
            triangles++;
            i += 2 + 11 * (GLint)feedback[i + 1];
        } else {
            fprintf(stderr, "unexpected feedback token %g\n", feedback[i]);
            return 5;
        }
    }
    printf("TRIANGLES %d\n", triangles);
    for (i = 0; i < used;) {
        int n = (int)feedback[i + 1];
        if (n != 3) {
            fprintf(stderr, "polygon with %d vertices\n", n);
            return 6;
        }
        for (v = 0; v < n; v++) {
            /* window (x, y, z) in the 2x2 viewport -> object space: x = 4 (xw - 1),
             * y = 4 (yw - 1), z = -4 (2 zw - 1); then RGBA, then STRQ */
            const GLfloat *f = feedback + i + 2 + 11 * v;
            printf("%s%.9g %.9g %.9g %.9g %.9g", v ? " " : "",
                   4.0 * (f[0] - 1.0), 4.0 * (f[1] - 1.0), -4.0 * (2.0 * f[2] - 1.0),
                   f[7], f[8]);
        }
        printf("\n");
        i += 2 + 11 * n;
    }
    return 0;
}
