/* cgpy's runtime oracle: the lab's host program, driven from the command line.
 *
 * NVIDIA's Cg runtime (libCg, libCgGL) on OpenGL with GLUT, profiles arbvp1/arbfp1, renders one
 * frame the way the lab's main.c did: cgCreateProgramFromFile, cgGLLoadProgram,
 * cgGLBindProgram, cgGLEnableProfile; gluPerspective, gluLookAt and glRotatef for the camera;
 * cgGLSetStateMatrixParameter for state matrices, cgSetParameterValuefr for uniforms,
 * cgGLSetTextureParameter/cgGLEnableTextureParameter for samplers; glutSolidTeapot(1.0), the
 * task-6 square in immediate mode, or any triangle stream.  It writes the colour buffer as a
 * PPM (top row first) and, when asked, the depth buffer as raw float32 (bottom row first).
 * Run it under xvfb-run; cgpy/oracle/cg_runtime.py builds it with gcc and drives it.
 *
 * usage: cg_host [options] -o OUT.ppm
 *   -vp FILE ENTRY        vertex program          -fp FILE ENTRY        fragment program
 *   -size W H             image size (512 512)    -clear R G B          clear colour
 *   -camera FOV NEAR FAR EX EY EZ ROTY ROTX       gluPerspective, gluLookAt, glRotatef
 *   -lookat CX CY CZ UX UY UZ                     gluLookAt's centre and up (0 0 0, 0 1 0)
 *   -mesh teapot|quad     what to draw            -state NAME MATRIX XFORM
 *   -uniform NAME N v1 .. vN                      -texture NAME FILE.pam FILTER
 *   -texture-of NAME KIND LAYERS WRAP FILE.pam FILTER   a texture of any KIND (1D 2D 3D CUBE
 *                         RECT): the PAM holds LAYERS images stacked top to bottom (a 3D
 *                         texture's slices, a cube map's six faces +X..-Z), each in GL memory
 *                         order (row 0 at t = 0) once the whole file is turned bottom-up;
 *                         WRAP repeat|clamp (cube maps and RECT always clamp)
 *   -attribute SEMANTIC SOURCE  (quad only: SOURCE tangent|bitangent|normal|texcoord)
 *   -stream FILE N SEMANTIC:K ...   draw N vertices (triangles) read from FILE: per vertex the
 *                                   K floats of each SEMANTIC in order, POSITION last
 *   -depth FILE           also write the depth buffer
 *   -cgarg ARG            a compiler option for both programs (-DNAME=VALUE, -I DIR)
 * MATRIX: MODELVIEW PROJECTION MODELVIEW_PROJECTION TEXTURE;
 * XFORM: IDENTITY TRANSPOSE INVERSE INVERSE_TRANSPOSE; FILTER: nearest linear mipmap;
 * SEMANTIC: POSITION NORMAL COLOR0 COLOR1 TEXCOORD0-7 TANGENT BINORMAL ATTR0-15.
 * Textures are PAM files (P7, RGB_ALPHA, top row first).
 * Exit status 0 on success, 1 on a Cg or GL failure (the compiler listing on stderr), 2 on
 * bad usage.
 *
 * cg_host -chain DESCRIPTION draws a RetroArch shader chain instead (cg_chain.c, built into the
 * same program).
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glut.h>
#include <GL/glu.h>
#include <GL/glext.h>
#include <Cg/cg.h>
#include <Cg/cgGL.h>

#define MAX_ITEMS 64
#define MAX_VALUES 256
#define MAX_SLOTS 16

typedef struct { const char *name, *matrix, *xform; } StateArg;
typedef struct { const char *name; int n; float v[MAX_VALUES]; } UniformArg;
typedef struct { const char *name, *file, *filter, *kind, *wrap; int layers; } TextureArg;
typedef struct { const char *semantic, *source; } AttributeArg;
typedef struct { char semantic[32]; int k; } Slot;

int run_chain(const char *description); /* cg_chain.c */

static CGcontext context;
static const char *compiler_args[MAX_ITEMS + 1];
static int n_compiler_args;

static void fail(const char *what, const char *detail)
{
    fprintf(stderr, "cg_host: %s%s%s\n", what, detail ? ": " : "", detail ? detail : "");
    exit(1);
}

static void usage(const char *why)
{
    fprintf(stderr, "cg_host: %s (see the comment at the top of cg_host.c)\n", why);
    exit(2);
}

static void check_cg(const char *situation)
{
    CGerror error;
    const char *text = cgGetLastErrorString(&error);
    if (error != CG_NO_ERROR) {
        const char *listing = cgGetLastListing(context);
        fprintf(stderr, "cg_host: %s: %s\n", situation, text);
        if (listing)
            fprintf(stderr, "%s\n", listing);
        exit(1);
    }
}

#include "cg_gl_io.h"

static CGprogram load_program(const char *file, const char *entry, CGprofile profile)
{
    CGprogram program = cgCreateProgramFromFile(context, CG_SOURCE, file, profile, entry,
                                                 compiler_args);
    check_cg(file);
    cgGLLoadProgram(program);
    check_cg(file);
    return program;
}

/* A parameter by name in either program (NULL if neither has it). */
static CGparameter find(CGprogram vp, CGprogram fp, const char *name, CGparameter *other)
{
    CGparameter a = cgGetNamedParameter(vp, name);
    CGparameter b = cgGetNamedParameter(fp, name);
    *other = (a && b) ? b : NULL;
    return a ? a : b;
}

static CGGLenum matrix_enum(const char *s)
{
    if (!strcmp(s, "MODELVIEW")) return CG_GL_MODELVIEW_MATRIX;
    if (!strcmp(s, "PROJECTION")) return CG_GL_PROJECTION_MATRIX;
    if (!strcmp(s, "MODELVIEW_PROJECTION")) return CG_GL_MODELVIEW_PROJECTION_MATRIX;
    if (!strcmp(s, "TEXTURE")) return CG_GL_TEXTURE_MATRIX;
    usage("unknown state matrix");
    return CG_GL_MODELVIEW_MATRIX;
}

static CGGLenum xform_enum(const char *s)
{
    if (!strcmp(s, "IDENTITY")) return CG_GL_MATRIX_IDENTITY;
    if (!strcmp(s, "TRANSPOSE")) return CG_GL_MATRIX_TRANSPOSE;
    if (!strcmp(s, "INVERSE")) return CG_GL_MATRIX_INVERSE;
    if (!strcmp(s, "INVERSE_TRANSPOSE")) return CG_GL_MATRIX_INVERSE_TRANSPOSE;
    usage("unknown state matrix transform");
    return CG_GL_MATRIX_IDENTITY;
}

/* A PAM image (P7, DEPTH 4, MAXVAL 255), top row first as the file has it. */
static unsigned char *read_pam(const char *file, int *w, int *h)
{
    FILE *f = fopen(file, "rb");
    char key[64];
    int depth = 0, maxval = 0;
    unsigned char *pixels;
    *w = *h = 0;
    if (!f)
        fail("cannot open texture", file);
    if (fscanf(f, "P7 ") != 0)
        fail("not a PAM file", file);
    while (fscanf(f, "%63s", key) == 1 && strcmp(key, "ENDHDR")) {
        if (!strcmp(key, "WIDTH")) { if (fscanf(f, "%d", w) != 1) fail("bad PAM", file); }
        else if (!strcmp(key, "HEIGHT")) { if (fscanf(f, "%d", h) != 1) fail("bad PAM", file); }
        else if (!strcmp(key, "DEPTH")) { if (fscanf(f, "%d", &depth) != 1) fail("bad PAM", file); }
        else if (!strcmp(key, "MAXVAL")) { if (fscanf(f, "%d", &maxval) != 1) fail("bad PAM", file); }
        else if (!strcmp(key, "TUPLTYPE")) { if (fscanf(f, "%63s", key) != 1) fail("bad PAM", file); }
        else fail("unknown PAM header field", key);
    }
    if (fgetc(f) != '\n' || depth != 4 || maxval != 255 || *w < 1 || *h < 1)
        fail("not an 8-bit RGBA PAM", file);
    pixels = malloc((size_t)(*w) * (*h) * 4);
    if (fread(pixels, 4, (size_t)(*w) * (*h), f) != (size_t)(*w) * (*h))
        fail("short PAM", file);
    fclose(f);
    return pixels;
}

static GLenum texture_target(const char *kind)
{
    if (!strcmp(kind, "1D")) return GL_TEXTURE_1D;
    if (!strcmp(kind, "2D")) return GL_TEXTURE_2D;
    if (!strcmp(kind, "3D")) return GL_TEXTURE_3D;
    if (!strcmp(kind, "CUBE")) return GL_TEXTURE_CUBE_MAP;
    if (!strcmp(kind, "RECT")) return GL_TEXTURE_RECTANGLE_ARB;
    usage("unknown texture kind");
    return GL_TEXTURE_2D;
}

/* The image's top row is at t = 1: OpenGL's first row is t = 0, so rows go in bottom-up (for
 * a stack of layers, the whole file turned bottom-up puts layer 0 first, in GL order). */
static GLuint make_texture(const TextureArg *t)
{
    int w, h, row, f;
    unsigned char *top_down = read_pam(t->file, &w, &h);
    unsigned char *bottom_up = malloc((size_t)w * h * 4);
    GLenum target = texture_target(t->kind);
    GLint wrap = (!strcmp(t->wrap, "clamp") || target == GL_TEXTURE_CUBE_MAP ||
                  target == GL_TEXTURE_RECTANGLE_ARB) ? GL_CLAMP_TO_EDGE : GL_REPEAT;
    int mipmap = !strcmp(t->filter, "mipmap") && target != GL_TEXTURE_RECTANGLE_ARB;
    int lh = h / (t->layers > 0 ? t->layers : 1);
    GLuint tex;
    if (t->layers < 1 || lh * t->layers != h)
        usage("a texture's PAM height is not LAYERS images");
    if (strcmp(t->filter, "nearest") && strcmp(t->filter, "linear") && strcmp(t->filter, "mipmap"))
        usage("unknown texture filter");
    for (row = 0; row < h; row++)
        memcpy(bottom_up + (size_t)row * w * 4, top_down + (size_t)(h - 1 - row) * w * 4,
               (size_t)w * 4);
    glGenTextures(1, &tex);
    glBindTexture(target, tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexParameteri(target, GL_TEXTURE_WRAP_S, wrap);
    glTexParameteri(target, GL_TEXTURE_WRAP_T, wrap);
    glTexParameteri(target, GL_TEXTURE_WRAP_R, wrap);
    if (mipmap) {
        glTexParameteri(target, GL_TEXTURE_MIN_FILTER, GL_LINEAR_MIPMAP_LINEAR);
        glTexParameteri(target, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    } else {
        GLint filter = !strcmp(t->filter, "nearest") ? GL_NEAREST : GL_LINEAR;
        glTexParameteri(target, GL_TEXTURE_MIN_FILTER, filter);
        glTexParameteri(target, GL_TEXTURE_MAG_FILTER, filter);
    }
    if (target == GL_TEXTURE_2D && mipmap) {
        /* the lab's host: gluBuild2DMipmaps (its chain differs from glGenerateMipmap's) */
        gluBuild2DMipmaps(GL_TEXTURE_2D, GL_RGBA8, w, h, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up);
    } else {
        if (target == GL_TEXTURE_1D)
            glTexImage1D(target, 0, GL_RGBA8, w, 0, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up);
        else if (target == GL_TEXTURE_3D)
            glTexImage3D(target, 0, GL_RGBA8, w, lh, t->layers, 0, GL_RGBA, GL_UNSIGNED_BYTE,
                         bottom_up);
        else if (target == GL_TEXTURE_CUBE_MAP) {
            if (t->layers != 6) usage("a cube map has six layers");
            for (f = 0; f < 6; f++)
                glTexImage2D(GL_TEXTURE_CUBE_MAP_POSITIVE_X + f, 0, GL_RGBA8, w, lh, 0, GL_RGBA,
                             GL_UNSIGNED_BYTE, bottom_up + (size_t)f * w * lh * 4);
        } else
            glTexImage2D(target, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up);
        if (mipmap)
            glGenerateMipmap(target);
    }
    free(top_down);
    free(bottom_up);
    return tex;
}

/* One vertex attribute sent where an arbvp1 program reads `semantic` (k of v's components;
 * the rest as OpenGL fills them: y, z = 0, w = 1). */
/* Task 6's square, centred on the origin, as two triangles (0,1,2) and (0,2,3). */
static void draw_quad(const AttributeArg *attributes, int n_attributes)
{
    static const float corner[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
    static const int order[6] = {0, 1, 2, 0, 2, 3};
    static const float normal[3] = {0, 0, 1}, tangent[3] = {1, 0, 0}, bitangent[3] = {0, 1, 0};
    int i, a;
    glBegin(GL_TRIANGLES);
    for (i = 0; i < 6; i++) {
        const float *c = corner[order[i]];
        float texcoord[2] = {c[0], c[1]};
        glNormal3fv(normal);
        glMultiTexCoord2f(GL_TEXTURE0, c[0], c[1]);
        for (a = 0; a < n_attributes; a++) {
            const char *s = attributes[a].source;
            const float *v = !strcmp(s, "tangent") ? tangent
                           : !strcmp(s, "bitangent") ? bitangent
                           : !strcmp(s, "normal") ? normal
                           : !strcmp(s, "texcoord") ? texcoord : NULL;
            if (!v)
                usage("attribute source must be tangent, bitangent, normal or texcoord");
            send_attribute(attributes[a].semantic, v, !strcmp(s, "texcoord") ? 2 : 3);
        }
        glVertex3f(c[0] - 0.5f, c[1] - 0.5f, 0.0f);
    }
    glEnd();
}

/* Triangles from a file of float32 vertices, each slot's components in order. */
static void draw_stream(const char *file, long n, const Slot *slots, int n_slots)
{
    FILE *f = fopen(file, "rb");
    int stride = 0, s, off;
    long i;
    float *data;
    for (s = 0; s < n_slots; s++)
        stride += slots[s].k;
    if (!f)
        fail("cannot open the vertex stream", file);
    data = malloc(sizeof(float) * stride * (n > 0 ? n : 1));
    if (fread(data, sizeof(float) * stride, (size_t)n, f) != (size_t)n)
        fail("short vertex stream", file);
    fclose(f);
    glBegin(GL_TRIANGLES);
    for (i = 0; i < n; i++) {
        const float *v = data + i * stride;
        for (s = 0, off = 0; s < n_slots; off += slots[s].k, s++) {
            if (!strcmp(slots[s].semantic, "POSITION")) {
                float p[4] = {0, 0, 0, 1};
                memcpy(p, v + off, sizeof(float) * (slots[s].k < 4 ? slots[s].k : 4));
                glVertex4fv(p);
            } else {
                send_attribute(slots[s].semantic, v + off, slots[s].k);
            }
        }
    }
    glEnd();
    free(data);
}

int main(int argc, char **argv)
{
    const char *vp_file = NULL, *vp_entry = "main", *fp_file = NULL, *fp_entry = "main";
    const char *mesh = "teapot", *out = NULL, *depth_out = NULL, *stream = NULL;
    int width = 512, height = 512, i, n_state = 0, n_uniform = 0, n_texture = 0, n_attribute = 0;
    int n_slots = 0;
    long stream_n = 0;
    float clear[3] = {0.0f, 0.0f, 0.3f};
    double fov = 45, znear = 1, zfar = 100, eye[3] = {0, 0, 4}, rot_y = 0, rot_x = 0;
    double center[3] = {0, 0, 0}, up[3] = {0, 1, 0};
    static StateArg state[MAX_ITEMS];
    static UniformArg uniform[MAX_ITEMS];
    static TextureArg texture[MAX_ITEMS];
    static GLuint texture_id[MAX_ITEMS];
    static AttributeArg attribute[MAX_ITEMS];
    static Slot slots[MAX_SLOTS];
    CGprogram vp, fp;
    CGparameter p, q;
    int glut_argc = 1;
    char *glut_argv[] = {"cg_host", NULL};
    GLenum gl_error;

    if (argc == 3 && !strcmp(argv[1], "-chain"))
        return run_chain(argv[2]);
#define NEED(k) if (i + (k) >= argc) usage("missing value after an option")
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-vp")) { NEED(2); vp_file = argv[++i]; vp_entry = argv[++i]; }
        else if (!strcmp(a, "-fp")) { NEED(2); fp_file = argv[++i]; fp_entry = argv[++i]; }
        else if (!strcmp(a, "-size")) { NEED(2); width = atoi(argv[++i]); height = atoi(argv[++i]); }
        else if (!strcmp(a, "-clear")) {
            NEED(3);
            clear[0] = atof(argv[++i]); clear[1] = atof(argv[++i]); clear[2] = atof(argv[++i]);
        } else if (!strcmp(a, "-camera")) {
            NEED(8);
            fov = atof(argv[++i]); znear = atof(argv[++i]); zfar = atof(argv[++i]);
            eye[0] = atof(argv[++i]); eye[1] = atof(argv[++i]); eye[2] = atof(argv[++i]);
            rot_y = atof(argv[++i]); rot_x = atof(argv[++i]);
        } else if (!strcmp(a, "-lookat")) {
            int k;
            NEED(6);
            for (k = 0; k < 3; k++) center[k] = atof(argv[++i]);
            for (k = 0; k < 3; k++) up[k] = atof(argv[++i]);
        } else if (!strcmp(a, "-mesh")) { NEED(1); mesh = argv[++i]; }
        else if (!strcmp(a, "-o")) { NEED(1); out = argv[++i]; }
        else if (!strcmp(a, "-depth")) { NEED(1); depth_out = argv[++i]; }
        else if (!strcmp(a, "-cgarg")) {
            NEED(1);
            if (n_compiler_args == MAX_ITEMS) usage("too many -cgarg options");
            compiler_args[n_compiler_args++] = argv[++i];
        }
        else if (!strcmp(a, "-state")) {
            NEED(3);
            if (n_state == MAX_ITEMS) usage("too many -state options");
            state[n_state].name = argv[++i]; state[n_state].matrix = argv[++i];
            state[n_state++].xform = argv[++i];
        } else if (!strcmp(a, "-uniform")) {
            int k, n;
            NEED(2);
            if (n_uniform == MAX_ITEMS) usage("too many -uniform options");
            uniform[n_uniform].name = argv[++i];
            n = atoi(argv[++i]);
            if (n < 1 || n > MAX_VALUES) usage("a uniform has 1 to 256 values");
            NEED(n);
            for (k = 0; k < n; k++) uniform[n_uniform].v[k] = (float)atof(argv[++i]);
            uniform[n_uniform++].n = n;
        } else if (!strcmp(a, "-texture")) {
            NEED(3);
            if (n_texture == MAX_ITEMS) usage("too many -texture options");
            texture[n_texture].name = argv[++i]; texture[n_texture].file = argv[++i];
            texture[n_texture].kind = "2D"; texture[n_texture].wrap = "repeat";
            texture[n_texture].layers = 1;
            texture[n_texture++].filter = argv[++i];
        } else if (!strcmp(a, "-texture-of")) {
            NEED(6);
            if (n_texture == MAX_ITEMS) usage("too many -texture options");
            texture[n_texture].name = argv[++i]; texture[n_texture].kind = argv[++i];
            texture[n_texture].layers = atoi(argv[++i]); texture[n_texture].wrap = argv[++i];
            texture[n_texture].file = argv[++i];
            texture[n_texture++].filter = argv[++i];
        } else if (!strcmp(a, "-attribute")) {
            NEED(2);
            if (n_attribute == MAX_ITEMS) usage("too many -attribute options");
            attribute[n_attribute].semantic = argv[++i];
            attribute[n_attribute++].source = argv[++i];
        } else if (!strcmp(a, "-stream")) {
            NEED(2);
            stream = argv[++i];
            stream_n = atol(argv[++i]);
            while (i + 1 < argc && argv[i + 1][0] != '-') {
                const char *colon = strchr(argv[++i], ':');
                size_t len = colon ? (size_t)(colon - argv[i]) : 0;
                if (!colon || len == 0 || len >= sizeof slots[0].semantic || n_slots == MAX_SLOTS)
                    usage("-stream slots are SEMANTIC:K");
                memcpy(slots[n_slots].semantic, argv[i], len);
                slots[n_slots].semantic[len] = 0;
                slots[n_slots].k = atoi(colon + 1);
                if (slots[n_slots].k < 1 || slots[n_slots].k > 4) usage("K is 1 to 4");
                n_slots++;
            }
            if (n_slots == 0 || strcmp(slots[n_slots - 1].semantic, "POSITION"))
                usage("the last -stream slot must be POSITION");
            mesh = "stream";
        } else usage("unknown option");
    }
    if (!vp_file || !fp_file || !out)
        usage("-vp, -fp and -o are required");
    if (n_attribute && strcmp(mesh, "quad"))
        usage("-attribute works with the quad only");

    glutInit(&glut_argc, glut_argv);
    glutInitDisplayMode(GLUT_RGB | GLUT_DOUBLE | GLUT_DEPTH);
    glutInitWindowSize(width, height);
    glutCreateWindow("cg_host");

    context = cgCreateContext();
    check_cg("creating the Cg context");
    cgGLSetManageTextureParameters(context, CG_FALSE);
    vp = load_program(vp_file, vp_entry, CG_PROFILE_ARBVP1);
    fp = load_program(fp_file, fp_entry, CG_PROFILE_ARBFP1);

    glViewport(0, 0, width, height);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(fov, (double)width / height, znear, zfar);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    gluLookAt(eye[0], eye[1], eye[2], center[0], center[1], center[2], up[0], up[1], up[2]);
    glRotatef((float)rot_y, 0, 1, 0);
    glRotatef((float)rot_x, 1, 0, 0);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glClearColor(clear[0], clear[1], clear[2], 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);

    cgGLBindProgram(vp);
    cgGLEnableProfile(CG_PROFILE_ARBVP1);
    cgGLBindProgram(fp);
    cgGLEnableProfile(CG_PROFILE_ARBFP1);
    check_cg("binding the programs");

    for (i = 0; i < n_state; i++) {
        p = find(vp, fp, state[i].name, &q);
        if (!p) fail("no such state matrix parameter", state[i].name);
        cgGLSetStateMatrixParameter(p, matrix_enum(state[i].matrix), xform_enum(state[i].xform));
        if (q) cgGLSetStateMatrixParameter(q, matrix_enum(state[i].matrix), xform_enum(state[i].xform));
        check_cg(state[i].name);
    }
    for (i = 0; i < n_uniform; i++) {
        p = find(vp, fp, uniform[i].name, &q);
        if (!p) fail("no such uniform", uniform[i].name);
        cgSetParameterValuefr(p, uniform[i].n, uniform[i].v);
        if (q) cgSetParameterValuefr(q, uniform[i].n, uniform[i].v);
        check_cg(uniform[i].name);
    }
    /* Make every texture first: creating one binds it to the active unit, which would undo
     * the binding cgGLEnableTextureParameter made for an earlier sampler. */
    for (i = 0; i < n_texture; i++)
        texture_id[i] = make_texture(&texture[i]);
    for (i = 0; i < n_texture; i++) {
        p = find(vp, fp, texture[i].name, &q);
        if (!p) fail("no such sampler", texture[i].name);
        cgGLSetTextureParameter(p, texture_id[i]);
        cgGLEnableTextureParameter(p);
        check_cg(texture[i].name);
    }
    cgUpdateProgramParameters(vp);
    cgUpdateProgramParameters(fp);
    check_cg("updating parameters");

    if (!strcmp(mesh, "teapot"))
        glutSolidTeapot(1.0);
    else if (!strcmp(mesh, "quad"))
        draw_quad(attribute, n_attribute);
    else if (!strcmp(mesh, "stream"))
        draw_stream(stream, stream_n, slots, n_slots);
    else
        usage("mesh must be teapot or quad (or use -stream)");
    glFinish();
    gl_error = glGetError();
    if (gl_error != GL_NO_ERROR)
        fail("OpenGL error", (const char *)gluErrorString(gl_error));
    write_ppm(out, width, height);
    if (depth_out)
        write_depth(depth_out, width, height);
    cgDestroyContext(context);
    return 0;
}
