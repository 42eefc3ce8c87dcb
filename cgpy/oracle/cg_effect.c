/* cgpy's effect oracle: NVIDIA's Cg runtime draws a CgFX technique, every pass in order.
 *
 * The CgFX host the toolkit's demos are: cgCreateContext, cgGLRegisterStates,
 * cgGLSetManageTextureParameters(TRUE), cgCreateEffectFromFile, cgValidateTechnique (the first
 * valid technique unless one is named); effect parameters set by name
 * (cgSetParameterValuefr) and the SAS matrices by semantic with cgGLSetStateMatrixParameter;
 * samplers given a texture with cgGLSetupSampler; then per pass cgSetPassState, the mesh,
 * cgResetPassState.  The camera is the lab's (gluPerspective, gluLookAt, glRotatef), the
 * host's state depth test LESS, no culling.  It writes the colour buffer as a PPM (top row
 * first) and the depth buffer as raw float32 (bottom row first).  Run it under xvfb-run;
 * cgpy/oracle/cg_effect.py builds it with gcc and drives it.
 *
 * usage: cg_effect -fx FILE TECHNIQUE [options] -o OUT.ppm   (TECHNIQUE - : the first valid)
 *   -size W H  -clear R G B  -camera FOV NEAR FAR EX EY EZ ROTY ROTX  -lookat CX CY CZ UX UY UZ
 *   -param NAME N v1 .. vN     an effect parameter's value (row by row)
 *   -statematrix NAME M X      cgGLSetStateMatrixParameter(NAME, M, X) under the lab's matrices:
 *                              M MODELVIEW|PROJECTION|TEXTURE|MODELVIEW_PROJECTION,
 *                              X IDENTITY|INVERSE|TRANSPOSE|INVERSE_TRANSPOSE
 *   -sampler NAME FILE.pam FILTER WRAP
 *                              a sampler parameter's 2D texture (PAM, top row first), its
 *                              texture object's filter (linear, nearest, mipmap: trilinear)
 *                              and wrap (repeat, clamp: to edge) as cgpy draws a sampler
 *                              whose sampler_state does not say; cgGLSetupSampler then
 *                              applies the sampler_state
 *   -mesh teapot | -stream FILE N SEMANTIC:K ... (triangles; POSITION last)
 *   -cgarg ARG                 a compiler option for the effect
 *   -connect NAME N I1 .. IN   connect effect parameters I1..IN (struct instances) to the
 *                              interface parameter NAME: cgSetArraySize(NAME, N) and
 *                              cgConnectParameter(Ik, element k), as cgfx_interfaces.c does
 *   -depth FILE
 * SAS semantics bound here: World, View, Projection, WorldView, ViewProjection,
 * WorldViewProjection with Inverse, Transpose, InverseTranspose, and the toolkit's ModelView,
 * ModelViewProjection (and ModelViewProj, WorldViewProj, ViewProj, ...IT, and the toolkit's
 * InverseModelView, InverseModelViewProjection); names in any case.
 * Exit status 0 on success, 1 on a Cg or GL failure (the listing on stderr), 2 on bad usage.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glut.h>
#include <GL/glu.h>
#include <GL/glext.h>
#include <Cg/cg.h>
#include <Cg/cgGL.h>

#define MAX_ITEMS 64
#define MAX_VALUES 256
#define MAX_SLOTS 16

typedef struct { const char *name; int n; float v[MAX_VALUES]; } ParamArg;
typedef struct { const char *name; CGGLenum matrix, xform; } StateMatrixArg;
typedef struct { const char *name, *file, *filter, *wrap; } SamplerArg;
typedef struct { char semantic[32]; int k; } Slot;

static CGcontext context;

static void fail(const char *what, const char *detail)
{
    fprintf(stderr, "cg_effect: %s%s%s\n", what, detail ? ": " : "", detail ? detail : "");
    exit(1);
}

static void usage(const char *why)
{
    fprintf(stderr, "cg_effect: %s (see the comment at the top of cg_effect.c)\n", why);
    exit(2);
}

static void check_cg(const char *situation)
{
    CGerror error;
    const char *text = cgGetLastErrorString(&error);
    if (error != CG_NO_ERROR) {
        const char *listing = cgGetLastListing(context);
        fprintf(stderr, "cg_effect: %s: %s\n", situation, text);
        if (listing)
            fprintf(stderr, "%s\n", listing);
        exit(1);
    }
}

#include "cg_gl_io.h"

static unsigned char *read_pam(const char *file, int *w, int *h)
{
    FILE *f = fopen(file, "rb");
    char key[64];
    int depth = 0, maxval = 0;
    unsigned char *data;
    if (!f) fail("cannot open", file);
    if (fscanf(f, "P7 ") != 0) fail("not a PAM", file);
    while (fscanf(f, "%63s", key) == 1 && strcmp(key, "ENDHDR")) {
        if (!strcmp(key, "WIDTH")) { if (fscanf(f, "%d", w) != 1) fail("bad PAM", file); }
        else if (!strcmp(key, "HEIGHT")) { if (fscanf(f, "%d", h) != 1) fail("bad PAM", file); }
        else if (!strcmp(key, "DEPTH")) { if (fscanf(f, "%d", &depth) != 1) fail("bad PAM", file); }
        else if (!strcmp(key, "MAXVAL")) { if (fscanf(f, "%d", &maxval) != 1) fail("bad PAM", file); }
        else if (!strcmp(key, "TUPLTYPE")) { if (fscanf(f, "%63s", key) != 1) fail("bad PAM", file); }
    }
    if (depth != 4 || maxval != 255 || *w < 1 || *h < 1) fail("PAM must be RGBA, 8 bits", file);
    fgetc(f);
    data = malloc((size_t)*w * *h * 4);
    if (fread(data, 4, (size_t)*w * *h, f) != (size_t)*w * *h) fail("short PAM", file);
    fclose(f);
    return data;
}

/* A 2D texture, rows bottom-up (t = 0 first), filtered and wrapped as cgpy draws a sampler
 * with no sampler_state; cgGLSetupSampler then applies the sampler_state on top. */
static GLuint make_texture(const char *file, const char *filter, const char *wrap)
{
    int w, h, row;
    unsigned char *top_down = read_pam(file, &w, &h);
    unsigned char *bottom_up = malloc((size_t)w * h * 4);
    GLuint tex;
    for (row = 0; row < h; row++)
        memcpy(bottom_up + (size_t)row * w * 4, top_down + (size_t)(h - 1 - row) * w * 4,
               (size_t)w * 4);
    glGenTextures(1, &tex);
    glBindTexture(GL_TEXTURE_2D, tex);
    glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
    glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, bottom_up);
    glGenerateMipmap(GL_TEXTURE_2D);
    if (!strcmp(filter, "nearest")) {
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_NEAREST);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    } else {
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                        strcmp(filter, "mipmap") ? GL_LINEAR : GL_LINEAR_MIPMAP_LINEAR);
        glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    }
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, strcmp(wrap, "clamp") ? GL_REPEAT
                                                                          : GL_CLAMP_TO_EDGE);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, strcmp(wrap, "clamp") ? GL_REPEAT
                                                                          : GL_CLAMP_TO_EDGE);
    free(top_down);
    free(bottom_up);
    return tex;
}

static void draw_stream(const float *data, long n, const Slot *slots, int n_slots)
{
    int stride = 0, s, off;
    long i;
    for (s = 0; s < n_slots; s++)
        stride += slots[s].k;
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
}

static float *read_stream(const char *file, long n, const Slot *slots, int n_slots)
{
    FILE *f = fopen(file, "rb");
    int stride = 0, s;
    float *data;
    for (s = 0; s < n_slots; s++)
        stride += slots[s].k;
    if (!f)
        fail("cannot open the vertex stream", file);
    data = malloc(sizeof(float) * stride * (n > 0 ? n : 1));
    if (fread(data, sizeof(float) * stride, (size_t)n, f) != (size_t)n)
        fail("short vertex stream", file);
    fclose(f);
    return data;
}

/* What the modelview holds while a SAS matrix is read: the whole lab transform, the camera
 * alone (View, ViewProjection) or the object's turn alone (World). */
enum { MV_FULL, MV_VIEW, MV_WORLD };
typedef struct { const char *name; int modelview; CGGLenum matrix; } SasBase;

static const SasBase SAS_BASES[] = {
    {"WorldViewProjection", MV_FULL, CG_GL_MODELVIEW_PROJECTION_MATRIX},
    {"ModelViewProjection", MV_FULL, CG_GL_MODELVIEW_PROJECTION_MATRIX},
    {"WorldViewProj", MV_FULL, CG_GL_MODELVIEW_PROJECTION_MATRIX},
    {"ModelViewProj", MV_FULL, CG_GL_MODELVIEW_PROJECTION_MATRIX},
    {"ViewProjection", MV_VIEW, CG_GL_MODELVIEW_PROJECTION_MATRIX},
    {"ViewProj", MV_VIEW, CG_GL_MODELVIEW_PROJECTION_MATRIX},
    {"WorldView", MV_FULL, CG_GL_MODELVIEW_MATRIX},
    {"ModelView", MV_FULL, CG_GL_MODELVIEW_MATRIX},
    {"Projection", MV_FULL, CG_GL_PROJECTION_MATRIX},
    {"World", MV_WORLD, CG_GL_MODELVIEW_MATRIX},
    {"View", MV_VIEW, CG_GL_MODELVIEW_MATRIX},
};
static const struct { const char *suffix; CGGLenum xform; } SAS_SUFFIXES[] = {
    {"InverseTranspose", CG_GL_MATRIX_INVERSE_TRANSPOSE},
    {"IT", CG_GL_MATRIX_INVERSE_TRANSPOSE},
    {"Inverse", CG_GL_MATRIX_INVERSE},
    {"Transpose", CG_GL_MATRIX_TRANSPOSE},
    {"", CG_GL_MATRIX_IDENTITY},
};

/* Spellings outside the base + suffix pattern (gs_quadnormal.cgfx: InverseModelView). */
static const struct { const char *name; CGGLenum matrix, xform; } SAS_WHOLE[] = {
    {"InverseModelView", CG_GL_MODELVIEW_MATRIX, CG_GL_MATRIX_INVERSE},
    {"InverseModelViewProjection", CG_GL_MODELVIEW_PROJECTION_MATRIX, CG_GL_MATRIX_INVERSE},
};

/* The SAS binding of `semantic`, if it is one: 1 and the three parts, else 0. */
static int sas_lookup(const char *semantic, int *modelview, CGGLenum *matrix, CGGLenum *xform)
{
    size_t b, s, n = strlen(semantic);
    for (b = 0; b < sizeof SAS_WHOLE / sizeof SAS_WHOLE[0]; b++) {
        if (!strcasecmp(semantic, SAS_WHOLE[b].name)) {
            *modelview = MV_FULL;
            *matrix = SAS_WHOLE[b].matrix;
            *xform = SAS_WHOLE[b].xform;
            return 1;
        }
    }
    for (b = 0; b < sizeof SAS_BASES / sizeof SAS_BASES[0]; b++) {
        size_t len = strlen(SAS_BASES[b].name);
        if (n < len || strncasecmp(semantic, SAS_BASES[b].name, len))
            continue;
        for (s = 0; s < sizeof SAS_SUFFIXES / sizeof SAS_SUFFIXES[0]; s++) {
            if (!strcasecmp(semantic + len, SAS_SUFFIXES[s].suffix)) {
                *modelview = SAS_BASES[b].modelview;
                *matrix = SAS_BASES[b].matrix;
                *xform = SAS_SUFFIXES[s].xform;
                return 1;
            }
        }
    }
    return 0;
}

static CGGLenum state_enum(const char *text, int xform)
{
    static const struct { const char *name; CGGLenum value; } MATRICES[] = {
        {"MODELVIEW", CG_GL_MODELVIEW_MATRIX}, {"PROJECTION", CG_GL_PROJECTION_MATRIX},
        {"TEXTURE", CG_GL_TEXTURE_MATRIX},
        {"MODELVIEW_PROJECTION", CG_GL_MODELVIEW_PROJECTION_MATRIX},
    }, XFORMS[] = {
        {"IDENTITY", CG_GL_MATRIX_IDENTITY}, {"INVERSE", CG_GL_MATRIX_INVERSE},
        {"TRANSPOSE", CG_GL_MATRIX_TRANSPOSE},
        {"INVERSE_TRANSPOSE", CG_GL_MATRIX_INVERSE_TRANSPOSE},
    };
    size_t k;
    for (k = 0; k < 4; k++)
        if (!strcmp(text, (xform ? XFORMS : MATRICES)[k].name))
            return (xform ? XFORMS : MATRICES)[k].value;
    usage("-statematrix takes a matrix and a transform (MODELVIEW_PROJECTION INVERSE)");
    return CG_GL_MATRIX_IDENTITY;
}

int main(int argc, char **argv)
{
    const char *fx_file = NULL, *technique_name = "-", *out = NULL, *depth_out = NULL;
    const char *mesh = "teapot", *stream = NULL;
    const char *compiler_args[MAX_ITEMS + 1] = {NULL};
    int width = 512, height = 512, i, n_param = 0, n_sampler = 0, n_slots = 0, n_cgargs = 0;
    long stream_n = 0;
    float clear[3] = {0.0f, 0.0f, 0.3f}, *stream_data = NULL;
    double fov = 45, znear = 1, zfar = 100, eye[3] = {0, 0, 4}, rot_y = 0, rot_x = 0;
    double center[3] = {0, 0, 0}, up[3] = {0, 1, 0};
    static ParamArg param[MAX_ITEMS];
    static StateMatrixArg state_matrix[MAX_ITEMS];
    int n_state = 0;
    static SamplerArg sampler[MAX_ITEMS];
    static Slot slots[MAX_SLOTS];
    static const char *connect_name[MAX_ITEMS], **connect_to[MAX_ITEMS];
    static int connect_n[MAX_ITEMS];
    int n_connect = 0;
    int glut_argc = 1;
    char *glut_argv[] = {"cg_effect", NULL};
    CGeffect effect;
    CGtechnique technique;
    CGparameter p;
    CGpass pass;
    GLenum gl_error;

#define NEED(k) if (i + (k) >= argc) usage("missing value after an option")
    for (i = 1; i < argc; i++) {
        const char *a = argv[i];
        if (!strcmp(a, "-fx")) { NEED(2); fx_file = argv[++i]; technique_name = argv[++i]; }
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
            if (n_cgargs == MAX_ITEMS) usage("too many -cgarg options");
            compiler_args[n_cgargs++] = argv[++i];
        } else if (!strcmp(a, "-statematrix")) {
            NEED(3);
            if (n_state == MAX_ITEMS) usage("too many -statematrix options");
            state_matrix[n_state].name = argv[++i];
            state_matrix[n_state].matrix = state_enum(argv[++i], 0);
            state_matrix[n_state].xform = state_enum(argv[++i], 1);
            n_state++;
        } else if (!strcmp(a, "-param")) {
            int k, n;
            NEED(2);
            if (n_param == MAX_ITEMS) usage("too many -param options");
            param[n_param].name = argv[++i];
            n = atoi(argv[++i]);
            if (n < 1 || n > MAX_VALUES) usage("a parameter has 1 to 256 values");
            NEED(n);
            for (k = 0; k < n; k++) param[n_param].v[k] = (float)atof(argv[++i]);
            param[n_param++].n = n;
        } else if (!strcmp(a, "-connect")) {
            int n;
            NEED(2);
            if (n_connect == MAX_ITEMS) usage("too many -connect options");
            connect_name[n_connect] = argv[++i];
            n = atoi(argv[++i]);
            if (n < 1 || n > MAX_VALUES) usage("-connect takes 1 to 256 instances");
            NEED(n);
            connect_to[n_connect] = (const char **)&argv[i + 1];
            i += n;
            connect_n[n_connect++] = n;
        } else if (!strcmp(a, "-sampler")) {
            NEED(4);
            if (n_sampler == MAX_ITEMS) usage("too many -sampler options");
            sampler[n_sampler].name = argv[++i];
            sampler[n_sampler].file = argv[++i];
            sampler[n_sampler].filter = argv[++i];
            sampler[n_sampler++].wrap = argv[++i];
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
    if (!fx_file || !out)
        usage("-fx and -o are required");
    if (stream)
        stream_data = read_stream(stream, stream_n, slots, n_slots);

    glutInit(&glut_argc, glut_argv);
    glutInitDisplayMode(GLUT_RGB | GLUT_DOUBLE | GLUT_DEPTH | GLUT_STENCIL);
    glutInitWindowSize(width, height);
    glutCreateWindow("cg_effect");

    context = cgCreateContext();
    check_cg("creating the Cg context");
    cgGLRegisterStates(context);
    cgGLSetManageTextureParameters(context, CG_TRUE);
    effect = cgCreateEffectFromFile(context, fx_file, compiler_args);
    check_cg(fx_file);
    if (!effect)
        fail("cgCreateEffectFromFile failed", fx_file);
    for (i = 0; i < n_connect; i++) {
        CGparameter iface = cgGetNamedEffectParameter(effect, connect_name[i]);
        int k;
        if (!iface)
            fail("no such interface parameter", connect_name[i]);
        if (cgGetParameterType(iface) == CG_ARRAY)
            cgSetArraySize(iface, connect_n[i]);
        check_cg(connect_name[i]);
        for (k = 0; k < connect_n[i]; k++) {
            CGparameter instance = cgGetNamedEffectParameter(effect, connect_to[i][k]);
            if (!instance)
                fail("no such instance parameter", connect_to[i][k]);
            cgConnectParameter(instance, cgGetParameterType(iface) == CG_ARRAY
                               ? cgGetArrayParameter(iface, k) : iface);
            check_cg(connect_to[i][k]);
        }
    }

    for (technique = cgGetFirstTechnique(effect); technique;
         technique = cgGetNextTechnique(technique)) {
        const char *name = cgGetTechniqueName(technique);
        if (strcmp(technique_name, "-") && (!name || strcmp(name, technique_name)))
            continue;
        if (cgValidateTechnique(technique) == CG_TRUE)
            break;
        if (strcmp(technique_name, "-"))
            fail("the technique does not validate", technique_name);
    }
    if (!technique)
        fail("no technique validates", technique_name);

    glViewport(0, 0, width, height);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    gluPerspective(fov, (double)width / height, znear, zfar);
    glMatrixMode(GL_MODELVIEW);

    /* SAS matrices by semantic, each read with the modelview its base needs */
    for (p = cgGetFirstEffectParameter(effect); p; p = cgGetNextParameter(p)) {
        const char *semantic = cgGetParameterSemantic(p);
        int modelview;
        CGGLenum matrix, xform;
        if (!semantic || !*semantic || !sas_lookup(semantic, &modelview, &matrix, &xform))
            continue;
        glLoadIdentity();
        if (modelview != MV_WORLD)
            gluLookAt(eye[0], eye[1], eye[2], center[0], center[1], center[2], up[0], up[1], up[2]);
        if (modelview != MV_VIEW) {
            glRotatef((float)rot_y, 0, 1, 0);
            glRotatef((float)rot_x, 1, 0, 0);
        }
        cgGLSetStateMatrixParameter(p, matrix, xform);
        check_cg(semantic);
    }
    glLoadIdentity();
    gluLookAt(eye[0], eye[1], eye[2], center[0], center[1], center[2], up[0], up[1], up[2]);
    glRotatef((float)rot_y, 0, 1, 0);
    glRotatef((float)rot_x, 1, 0, 0);

    for (i = 0; i < n_state; i++) {
        p = cgGetNamedEffectParameter(effect, state_matrix[i].name);
        if (!p) fail("no such effect parameter", state_matrix[i].name);
        cgGLSetStateMatrixParameter(p, state_matrix[i].matrix, state_matrix[i].xform);
        check_cg(state_matrix[i].name);
    }
    for (i = 0; i < n_param; i++) {
        p = cgGetNamedEffectParameter(effect, param[i].name);
        if (!p) fail("no such effect parameter", param[i].name);
        cgSetParameterValuefr(p, param[i].n, param[i].v);
        check_cg(param[i].name);
    }
    for (i = 0; i < n_sampler; i++) {
        p = cgGetNamedEffectParameter(effect, sampler[i].name);
        if (!p) fail("no such sampler parameter", sampler[i].name);
        cgGLSetupSampler(p, make_texture(sampler[i].file, sampler[i].filter, sampler[i].wrap));
        check_cg(sampler[i].name);
    }

    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glDisable(GL_CULL_FACE);
    glClearColor(clear[0], clear[1], clear[2], 1.0f);
    glClearDepth(1.0);
    glClearStencil(0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT | GL_STENCIL_BUFFER_BIT);

    for (pass = cgGetFirstPass(technique); pass; pass = cgGetNextPass(pass)) {
        cgSetPassState(pass);
        check_cg("cgSetPassState");
        if (!strcmp(mesh, "teapot"))
            glutSolidTeapot(1.0);
        else if (!strcmp(mesh, "stream"))
            draw_stream(stream_data, stream_n, slots, n_slots);
        else
            usage("mesh must be teapot (or use -stream)");
        cgResetPassState(pass);
        check_cg("cgResetPassState");
    }
    glFinish();
    gl_error = glGetError();
    if (gl_error != GL_NO_ERROR)
        fail("OpenGL error", (const char *)gluErrorString(gl_error));
    write_ppm(out, width, height);
    if (depth_out)
        write_depth(depth_out, width, height);
    free(stream_data);
    cgDestroyContext(context);
    return 0;
}
