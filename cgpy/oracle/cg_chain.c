/* cg_host's chain mode: a RetroArch shader chain drawn by NVIDIA's Cg runtime the way RetroArch's
 * GL driver (gfx/drivers/gl2.c) and its Cg backend (gfx/drivers_shader/shader_gl_cg.c) draw it.
 *
 * usage: cg_host -chain DESCRIPTION
 *
 * DESCRIPTION is a text file written by cgpy/oracle/cg_chain.py, one directive a line (numbers
 * and names separated by blanks; every size and filter already resolved by RetroArch's rules):
 *   window W H                       the back buffer and viewport (the output size)
 *   texture TW TH NTEX MIN MAG WRAP MIPMAP
 *                                    the frame textures: size, how many (the history ring),
 *                                    their filter and wrap (pass 0's), whether to mipmap them
 *   frame FILE.pam COUNT             one frame to draw (RGBA, top row first) and its frame count
 *   lut NAME FILE.pam MIN MAG WRAP MIPMAP
 *   param NAME VALUE                 a #pragma parameter's current value
 *   alias NAME                       a pass alias: -DNAME_ALIAS for every program
 *   pass FILE.cg FBO W H TW TH FORMAT MIN MAG WRAP MIPMAP_INPUT FCMOD ALIAS
 *                                    FBO 1: the pass draws into a W x H region of a TW x TH
 *                                    texture of FORMAT (rgba8 srgb8 rgba32f) that the next pass
 *                                    samples with MIN/MAG/WRAP; FBO 0: the pass draws to the
 *                                    back buffer (the last pass); MIPMAP_INPUT 0/1; FCMOD the
 *                                    frame_count_mod (0 none); ALIAS or -
 *   stock                            after the passes, RetroArch's stock pass draws the last FBO
 *                                    to the back buffer (the last pass had a scale)
 *   out PATTERN                      where frame k's picture goes (printf pattern, PPM)
 *   dump PATTERN                     also each FBO pass's W x H region as float32 RGBA, bottom
 *                                    row first (printf pattern with frame then pass)
 * MIN/MAG: nearest linear nearest_mipmap_nearest linear_mipmap_nearest linear_mipmap_linear;
 * WRAP: clamp_to_border clamp_to_edge repeat mirrored_repeat.
 *
 * Every Cg call is the one shader_gl_cg.c makes, in its order: cgGLGetLatestProfile and
 * cgGLSetOptimalOptions, cgCreateProgramFromFile with -DPARAMETER_UNIFORM and the alias
 * defines, entries main_vertex/main_fragment, cgGLLoadProgram, cgGLBindProgram; the varying
 * inputs found by semantic and bound with cgGLSetParameterPointer/cgGLEnableClientState;
 * cgGLSetParameter2f/1f for IN, ORIG, PREV*, PASS*, PASSPREV*, aliases and parameters;
 * cgGLSetTextureParameter/cgGLEnableTextureParameter for samplers; cgGLSetMatrixParameterfc for
 * modelViewProj.  The GL side is gl2.c's: immutable 1-level storage for the frame and FBO
 * textures (glTexStorage2D, ARB_texture_storage), LUTs by glTexImage2D (+ glGenerateMipmap),
 * glClear before each pass, GL_FRAMEBUFFER_SRGB on for the FBO passes and off for the last one,
 * the quad as a 4-vertex triangle strip.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/glut.h>
#include <GL/glext.h>
#include <Cg/cg.h>
#include <Cg/cgGL.h>

#define MAX_PASSES 26
#define MAX_LUTS 16
#define MAX_PARAMS 256
#define MAX_FRAMES 1024
#define PREV_TEXTURES 7
#define MAX_ATTRIBS 512

typedef struct {
    CGparameter tex, vid_size_v, vid_size_f, tex_size_v, tex_size_f, coord;
} TexParams; /* struct cg_fbo_params */

typedef struct {
    GLuint tex;
    float input_size[2], tex_size[2], coord[8];
} TexInfo; /* struct video_tex_info */

typedef struct {
    char file[1024], alias[128], format[16], min[32], mag[32], wrap[32];
    int fbo, w, h, tw, th, mipmap_input, fcmod;
    CGprogram vprg, fprg;
    CGparameter vertex, tex, lut_tex, color, mvp;
    CGparameter vid_size_f, tex_size_f, out_size_f, frame_cnt_f, frame_dir_f;
    CGparameter vid_size_v, tex_size_v, out_size_v, frame_cnt_v, frame_dir_v;
    TexParams fbo_params[MAX_PASSES], orig, feedback, prev[PREV_TEXTURES];
    GLuint fbo_id, fbo_tex;
} Pass;

typedef struct { char name[128], file[1024], min[32], mag[32], wrap[32]; int mipmap; GLuint tex; } Lut;
typedef struct { char name[128]; float value; } Param;
typedef struct { char file[1024]; unsigned count; } Frame;

static CGcontext ctx;
static CGprofile vprof, fprof;
static Pass passes[MAX_PASSES + 1]; /* passes[n] is the stock pass when `stock` is given */
static int n_passes, stock;
static Lut luts[MAX_LUTS];
static int n_luts;
static Param params[MAX_PARAMS];
static int n_params;
static Frame frames[MAX_FRAMES];
static int n_frames;
static char alias_defines[MAX_PASSES][160];
static int n_aliases;
static int win_w = 0, win_h = 0, tex_w = 0, tex_h = 0, n_textures = 1, tex_mipmap;
static char tex_min[32], tex_mag[32], tex_wrap[32];
static char out_pattern[1024], dump_pattern[1024];
static CGparameter attribs[MAX_ATTRIBS];
static int n_attribs;

/* gl2.c's constant arrays */
static const GLfloat vertexes_flipped[] = {0, 1, 1, 1, 0, 0, 1, 0};
static const GLfloat vertexes[] = {0, 0, 1, 0, 0, 1, 1, 1};
static const GLfloat tex_coords[] = {0, 0, 1, 0, 0, 1, 1, 1};
static const GLfloat white_color[] = {1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};

/* The stock program of RetroArch's Cg backend (gfx/drivers/gl_shaders/opaque.cg.h), written
 * out here: colour times the texture, IN.mvp_matrix for the position. */
static const char *stock_program =
    "void main_vertex(float4 position : POSITION, float4 color : COLOR,\n"
    "   float2 texCoord : TEXCOORD0, uniform float4x4 modelViewProj,\n"
    "   out float4 oPosition : POSITION, out float4 oColor : COLOR,\n"
    "   out float2 otexCoord : TEXCOORD)\n"
    "{ oPosition = mul(modelViewProj, position); oColor = color; otexCoord = texCoord; }\n"
    "float4 main_fragment(float4 color : COLOR, float2 tex : TEXCOORD0,\n"
    "   uniform sampler2D s0 : TEXUNIT0) : COLOR\n"
    "{ return color * tex2D(s0, tex); }\n";

static void chain_fail(const char *what, const char *detail)
{
    fprintf(stderr, "cg_host: %s%s%s\n", what, detail ? ": " : "", detail ? detail : "");
    exit(1);
}

static void chain_usage(const char *why, int line)
{
    fprintf(stderr, "cg_host: chain description line %d: %s\n", line, why);
    exit(2);
}

static GLenum filter_enum(const char *s, int line)
{
    if (!strcmp(s, "nearest")) return GL_NEAREST;
    if (!strcmp(s, "linear")) return GL_LINEAR;
    if (!strcmp(s, "nearest_mipmap_nearest")) return GL_NEAREST_MIPMAP_NEAREST;
    if (!strcmp(s, "linear_mipmap_nearest")) return GL_LINEAR_MIPMAP_NEAREST;
    if (!strcmp(s, "linear_mipmap_linear")) return GL_LINEAR_MIPMAP_LINEAR;
    chain_usage("unknown filter", line);
    return GL_NEAREST;
}

/* gl2_wrap_type_to_enum on desktop GL */
static GLenum wrap_enum(const char *s, int line)
{
    if (!strcmp(s, "clamp_to_border")) return GL_CLAMP_TO_BORDER;
    if (!strcmp(s, "clamp_to_edge")) return GL_CLAMP_TO_EDGE;
    if (!strcmp(s, "repeat")) return GL_REPEAT;
    if (!strcmp(s, "mirrored_repeat")) return GL_MIRRORED_REPEAT;
    chain_usage("unknown wrap mode", line);
    return GL_CLAMP_TO_BORDER;
}

/* GL2_BIND_TEXTURE: bind, then wrap S/T, mag and min filters */
static void bind_texture(GLuint id, const char *wrap, const char *mag, const char *min)
{
    glBindTexture(GL_TEXTURE_2D, id);
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, wrap_enum(wrap, 0));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, wrap_enum(wrap, 0));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, filter_enum(mag, 0));
    glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, filter_enum(min, 0));
}

/* An 8-bit RGBA PAM, top row first (RetroArch uploads images top row first: row 0 is t = 0). */
static unsigned char *read_rgba_pam(const char *file, int *w, int *h)
{
    FILE *f = fopen(file, "rb");
    char key[64];
    int depth = 0, maxval = 0;
    unsigned char *pixels;
    *w = *h = 0;
    if (!f)
        chain_fail("cannot open image", file);
    if (fscanf(f, "P7 ") != 0)
        chain_fail("not a PAM file", file);
    while (fscanf(f, "%63s", key) == 1 && strcmp(key, "ENDHDR")) {
        int ok = 1;
        if (!strcmp(key, "WIDTH")) ok = fscanf(f, "%d", w) == 1;
        else if (!strcmp(key, "HEIGHT")) ok = fscanf(f, "%d", h) == 1;
        else if (!strcmp(key, "DEPTH")) ok = fscanf(f, "%d", &depth) == 1;
        else if (!strcmp(key, "MAXVAL")) ok = fscanf(f, "%d", &maxval) == 1;
        else if (!strcmp(key, "TUPLTYPE")) ok = fscanf(f, "%63s", key) == 1;
        else chain_fail("unknown PAM header field", key);
        if (!ok) chain_fail("bad PAM header", file);
    }
    if (fgetc(f) != '\n' || depth != 4 || maxval != 255 || *w < 1 || *h < 1)
        chain_fail("not an 8-bit RGBA PAM", file);
    pixels = malloc((size_t)(*w) * (*h) * 4);
    if (fread(pixels, 4, (size_t)(*w) * (*h), f) != (size_t)(*w) * (*h))
        chain_fail("short PAM", file);
    fclose(f);
    return pixels;
}

static void read_description(const char *file)
{
    FILE *f = fopen(file, "r");
    char line[4096], word[64];
    int lineno = 0;
    if (!f)
        chain_fail("cannot open the chain description", file);
    while (fgets(line, sizeof line, f)) {
        int used = 0;
        lineno++;
        if (sscanf(line, "%63s%n", word, &used) != 1 || word[0] == '#')
            continue;
        const char *rest = line + used;
        if (!strcmp(word, "window")) {
            if (sscanf(rest, "%d %d", &win_w, &win_h) != 2) chain_usage("window W H", lineno);
        } else if (!strcmp(word, "texture")) {
            if (sscanf(rest, "%d %d %d %31s %31s %31s %d", &tex_w, &tex_h, &n_textures, tex_min,
                       tex_mag, tex_wrap, &tex_mipmap) != 7)
                chain_usage("texture TW TH NTEX MIN MAG WRAP MIPMAP", lineno);
            if (n_textures < 1 || n_textures > 64) chain_usage("1 to 64 textures", lineno);
        } else if (!strcmp(word, "frame")) {
            Frame *fr = &frames[n_frames];
            if (n_frames == MAX_FRAMES) chain_usage("too many frames", lineno);
            if (sscanf(rest, "%1023s %u", fr->file, &fr->count) != 2)
                chain_usage("frame FILE COUNT", lineno);
            n_frames++;
        } else if (!strcmp(word, "lut")) {
            Lut *l = &luts[n_luts];
            if (n_luts == MAX_LUTS) chain_usage("too many LUTs", lineno);
            if (sscanf(rest, "%127s %1023s %31s %31s %31s %d", l->name, l->file, l->min, l->mag,
                       l->wrap, &l->mipmap) != 6)
                chain_usage("lut NAME FILE MIN MAG WRAP MIPMAP", lineno);
            filter_enum(l->min, lineno); filter_enum(l->mag, lineno); wrap_enum(l->wrap, lineno);
            n_luts++;
        } else if (!strcmp(word, "param")) {
            if (n_params == MAX_PARAMS) chain_usage("too many parameters", lineno);
            if (sscanf(rest, "%127s %f", params[n_params].name, &params[n_params].value) != 2)
                chain_usage("param NAME VALUE", lineno);
            n_params++;
        } else if (!strcmp(word, "alias")) {
            char name[128];
            if (n_aliases == MAX_PASSES || sscanf(rest, "%127s", name) != 1)
                chain_usage("alias NAME", lineno);
            snprintf(alias_defines[n_aliases++], sizeof alias_defines[0], "-D%s_ALIAS", name);
        } else if (!strcmp(word, "pass")) {
            Pass *p = &passes[n_passes];
            if (n_passes == MAX_PASSES) chain_usage("too many passes", lineno);
            if (sscanf(rest, "%1023s %d %d %d %d %d %15s %31s %31s %31s %d %d %127s", p->file,
                       &p->fbo, &p->w, &p->h, &p->tw, &p->th, p->format, p->min, p->mag,
                       p->wrap, &p->mipmap_input, &p->fcmod, p->alias) != 13)
                chain_usage("pass FILE FBO W H TW TH FORMAT MIN MAG WRAP MIPMAP FCMOD ALIAS",
                            lineno);
            if (!strcmp(p->alias, "-")) p->alias[0] = 0;
            if (strcmp(p->format, "rgba8") && strcmp(p->format, "srgb8") &&
                strcmp(p->format, "rgba32f"))
                chain_usage("FORMAT is rgba8, srgb8 or rgba32f", lineno);
            filter_enum(p->min, lineno); filter_enum(p->mag, lineno); wrap_enum(p->wrap, lineno);
            n_passes++;
        } else if (!strcmp(word, "stock")) {
            stock = 1;
        } else if (!strcmp(word, "out")) {
            if (sscanf(rest, "%1023s", out_pattern) != 1) chain_usage("out PATTERN", lineno);
        } else if (!strcmp(word, "dump")) {
            if (sscanf(rest, "%1023s", dump_pattern) != 1) chain_usage("dump PATTERN", lineno);
        } else {
            chain_usage("unknown directive", lineno);
        }
    }
    fclose(f);
    if (!n_passes || !n_frames || !win_w || !win_h || !tex_w || !out_pattern[0])
        chain_usage("a chain needs window, texture, frame, pass and out", lineno);
}

static void check_cg_chain(const char *situation, int fatal)
{
    CGerror error;
    const char *text = cgGetLastErrorString(&error);
    if (error != CG_NO_ERROR) {
        const char *listing = cgGetLastListing(ctx);
        fprintf(stderr, "cg_host: %s: %s\n", situation, text);
        if (listing)
            fprintf(stderr, "%s\n", listing);
        if (fatal)
            exit(1);
    }
}

/* gl_cg_compile_program: fragment first, then vertex, with the same arguments */
static void compile_pass(Pass *p, const char *source, int is_file)
{
    const char *argv[2 + MAX_PASSES];
    int argc = 0, i;
    argv[argc++] = "-DPARAMETER_UNIFORM";
    for (i = 0; i < n_aliases; i++)
        argv[argc++] = alias_defines[i];
    argv[argc] = NULL;
    if (is_file)
        p->fprg = cgCreateProgramFromFile(ctx, CG_SOURCE, source, fprof, "main_fragment", argv);
    else
        p->fprg = cgCreateProgram(ctx, CG_SOURCE, source, fprof, "main_fragment", argv);
    check_cg_chain(is_file ? source : "the stock program (fragment)", 1);
    if (is_file)
        p->vprg = cgCreateProgramFromFile(ctx, CG_SOURCE, source, vprof, "main_vertex", argv);
    else
        p->vprg = cgCreateProgram(ctx, CG_SOURCE, source, vprof, "main_vertex", argv);
    check_cg_chain(is_file ? source : "the stock program (vertex)", 1);
    cgGLLoadProgram(p->fprg);
    cgGLLoadProgram(p->vprg);
    check_cg_chain(is_file ? source : "the stock program", 1);
}

/* gl_cg_set_program_base_attrib */
static void base_attribs(Pass *p)
{
    CGparameter param = cgGetFirstParameter(p->vprg, CG_PROGRAM);
    for (; param; param = cgGetNextParameter(param)) {
        const char *semantic;
        if (cgGetParameterDirection(param) != CG_IN ||
            cgGetParameterVariability(param) != CG_VARYING)
            continue;
        semantic = cgGetParameterSemantic(param);
        if (!semantic)
            continue;
        if (!strcmp(semantic, "TEXCOORD") || !strcmp(semantic, "TEXCOORD0")) p->tex = param;
        else if (!strcmp(semantic, "COLOR") || !strcmp(semantic, "COLOR0")) p->color = param;
        else if (!strcmp(semantic, "POSITION")) p->vertex = param;
        else if (!strcmp(semantic, "TEXCOORD1")) p->lut_tex = param;
    }
    if (!p->tex) p->tex = cgGetNamedParameter(p->vprg, "IN.tex_coord");
    if (!p->color) p->color = cgGetNamedParameter(p->vprg, "IN.color");
    if (!p->vertex) p->vertex = cgGetNamedParameter(p->vprg, "IN.vertex_coord");
    if (!p->lut_tex) p->lut_tex = cgGetNamedParameter(p->vprg, "IN.lut_tex_coord");
}

/* gl_cg_set_pass_attrib: the first name found for a slot keeps it */
static void pass_attrib(Pass *p, TexParams *t, const char *attr)
{
    char buf[192];
    snprintf(buf, sizeof buf, "%s.texture", attr);
    if (!t->tex) t->tex = cgGetNamedParameter(p->fprg, buf);
    snprintf(buf, sizeof buf, "%s.video_size", attr);
    if (!t->vid_size_v) t->vid_size_v = cgGetNamedParameter(p->vprg, buf);
    if (!t->vid_size_f) t->vid_size_f = cgGetNamedParameter(p->fprg, buf);
    snprintf(buf, sizeof buf, "%s.texture_size", attr);
    if (!t->tex_size_v) t->tex_size_v = cgGetNamedParameter(p->vprg, buf);
    if (!t->tex_size_f) t->tex_size_f = cgGetNamedParameter(p->fprg, buf);
    snprintf(buf, sizeof buf, "%s.tex_coord", attr);
    if (!t->coord) t->coord = cgGetNamedParameter(p->vprg, buf);
}

static void named_tex_params(Pass *p, TexParams *t, const char *attr)
{
    memset(t, 0, sizeof *t);
    pass_attrib(p, t, attr);
}

/* gl_cg_set_program_attributes for program i (1-based: passes[i - 1]) */
static void program_attributes(int i)
{
    Pass *p = &passes[i - 1];
    int j;
    static const char *prev_names[PREV_TEXTURES] = {"PREV", "PREV1", "PREV2", "PREV3",
                                                    "PREV4", "PREV5", "PREV6"};
    cgGLBindProgram(p->fprg);
    cgGLBindProgram(p->vprg);
    base_attribs(p);
    p->vid_size_f = cgGetNamedParameter(p->fprg, "IN.video_size");
    p->tex_size_f = cgGetNamedParameter(p->fprg, "IN.texture_size");
    p->out_size_f = cgGetNamedParameter(p->fprg, "IN.output_size");
    p->frame_cnt_f = cgGetNamedParameter(p->fprg, "IN.frame_count");
    p->frame_dir_f = cgGetNamedParameter(p->fprg, "IN.frame_direction");
    p->vid_size_v = cgGetNamedParameter(p->vprg, "IN.video_size");
    p->tex_size_v = cgGetNamedParameter(p->vprg, "IN.texture_size");
    p->out_size_v = cgGetNamedParameter(p->vprg, "IN.output_size");
    p->frame_cnt_v = cgGetNamedParameter(p->vprg, "IN.frame_count");
    p->frame_dir_v = cgGetNamedParameter(p->vprg, "IN.frame_direction");
    p->mvp = cgGetNamedParameter(p->vprg, "modelViewProj");
    if (!p->mvp)
        p->mvp = cgGetNamedParameter(p->vprg, "IN.mvp_matrix");
    named_tex_params(p, &p->orig, "ORIG");
    named_tex_params(p, &p->feedback, "FEEDBACK");
    if (i > 1) {
        char name[64];
        snprintf(name, sizeof name, "PASSPREV%d", i);
        pass_attrib(p, &p->orig, name);
    }
    for (j = 0; j < PREV_TEXTURES; j++)
        named_tex_params(p, &p->prev[j], prev_names[j]);
    for (j = 0; j + 1 < i; j++) {
        char name[64];
        snprintf(name, sizeof name, "PASS%d", j + 1);
        pass_attrib(p, &p->fbo_params[j], name);
        snprintf(name, sizeof name, "PASSPREV%d", i - (j + 1));
        pass_attrib(p, &p->fbo_params[j], name);
        if (passes[j].alias[0])
            pass_attrib(p, &p->fbo_params[j], passes[j].alias);
    }
}

/* gl_cg_set_coord_array */
static void set_coord_array(CGparameter param, const GLfloat *ptr, int len)
{
    cgGLSetParameterPointer(param, len, GL_FLOAT, 0, ptr);
    cgGLEnableClientState(param);
    if (n_attribs < MAX_ATTRIBS)
        attribs[n_attribs++] = param;
}

/* gl_cg_reset_attrib */
static void reset_attribs(void)
{
    int i;
    for (i = 0; i < n_attribs; i++)
        cgGLDisableClientState(attribs[i]);
    n_attribs = 0;
}

static void set_2f(CGparameter p, float x, float y) { if (p) cgGLSetParameter2f(p, x, y); }
static void set_1f(CGparameter p, float x) { if (p) cgGLSetParameter1f(p, x); }

static void set_texture(CGparameter p, GLuint tex)
{
    if (p) {
        cgGLSetTextureParameter(p, tex);
        cgGLEnableTextureParameter(p);
    }
}

/* gl_cg_set_texture_info */
static void set_texture_info(const TexParams *t, const TexInfo *info)
{
    set_texture(t->tex, info->tex);
    set_2f(t->vid_size_v, info->input_size[0], info->input_size[1]);
    set_2f(t->vid_size_f, info->input_size[0], info->input_size[1]);
    set_2f(t->tex_size_v, info->tex_size[0], info->tex_size[1]);
    set_2f(t->tex_size_f, info->tex_size[0], info->tex_size[1]);
    if (t->coord)
        set_coord_array(t->coord, info->coord, 2);
}

/* gl_cg_set_params for program idx (1-based; n_passes + 1 is the stock pass) */
static void set_params(int idx, Pass *p, unsigned width, unsigned height, unsigned tw,
                       unsigned th, unsigned out_w, unsigned out_h, unsigned frame_count,
                       const TexInfo *info, const TexInfo *prev_info, const TexInfo *feedback,
                       const TexInfo *fbo_info, int fbo_info_cnt)
{
    int i;
    set_2f(p->vid_size_f, width, height);
    set_2f(p->tex_size_f, tw, th);
    set_2f(p->out_size_f, out_w, out_h);
    set_1f(p->frame_dir_f, 1.0f);
    set_2f(p->vid_size_v, width, height);
    set_2f(p->tex_size_v, tw, th);
    set_2f(p->out_size_v, out_w, out_h);
    set_1f(p->frame_dir_v, 1.0f);
    if (p->frame_cnt_f || p->frame_cnt_v) {
        unsigned modulo = idx <= n_passes ? (unsigned)passes[idx - 1].fcmod : 0;
        if (modulo)
            frame_count %= modulo;
        set_1f(p->frame_cnt_f, (float)frame_count);
        set_1f(p->frame_cnt_v, (float)frame_count);
    }
    for (i = 0; i < n_luts; i++) {
        set_texture(cgGetNamedParameter(p->fprg, luts[i].name), luts[i].tex);
        set_texture(cgGetNamedParameter(p->vprg, luts[i].name), luts[i].tex);
    }
    set_texture_info(&p->orig, info);
    set_texture_info(&p->feedback, feedback);
    for (i = 0; i < fbo_info_cnt; i++)
        set_texture_info(&p->fbo_params[i], &fbo_info[i]);
    for (i = 0; i < PREV_TEXTURES; i++)
        set_texture_info(&p->prev[i], &prev_info[i]);
    for (i = 0; i < n_params; i++) {
        set_1f(cgGetNamedParameter(p->vprg, params[i].name), params[i].value);
        set_1f(cgGetNamedParameter(p->fprg, params[i].name), params[i].value);
    }
}

/* gl_cg_set_coords and gl_cg_set_mvp */
static void set_coords_mvp(Pass *p, const GLfloat *vertex, const GLfloat *tex)
{
    /* matrix_4x4_ortho(0, 1, 0, 1, -1, 1), column-major as cgGLSetMatrixParameterfc takes it */
    static const float ortho[16] = {2, 0, 0, 0, 0, 2, 0, 0, 0, 0, -1, 0, -1, -1, 0, 1};
    if (p->vertex) set_coord_array(p->vertex, vertex, 2);
    if (p->tex) set_coord_array(p->tex, tex, 2);
    if (p->lut_tex) set_coord_array(p->lut_tex, tex_coords, 2);
    if (p->color) set_coord_array(p->color, white_color, 4);
    if (p->mvp) cgGLSetMatrixParameterfc(p->mvp, ortho);
}

/* gl_cg_use: reset the attributes, bind the pass's programs */
static void use_pass(Pass *p)
{
    reset_attribs();
    cgGLBindProgram(p->fprg);
    cgGLBindProgram(p->vprg);
}

static GLenum fbo_internal_format(const char *format)
{
    if (!strcmp(format, "rgba32f")) return GL_RGBA32F;
    if (!strcmp(format, "srgb8")) return GL_SRGB8_ALPHA8;
    return GL_RGBA8;
}

static void set_tex_coords(GLfloat *coords, float xamt, float yamt)
{
    memcpy(coords, tex_coords, sizeof tex_coords);
    coords[2] = xamt; coords[6] = xamt; coords[5] = yamt; coords[7] = yamt;
}

static void write_frame(int k)
{
    char name[1100];
    unsigned char *pixels = malloc((size_t)win_w * win_h * 3);
    FILE *f;
    int row;
    snprintf(name, sizeof name, out_pattern, k);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, win_w, win_h, GL_RGB, GL_UNSIGNED_BYTE, pixels);
    f = fopen(name, "wb");
    if (!f)
        chain_fail("cannot write", name);
    fprintf(f, "P6\n%d %d\n255\n", win_w, win_h);
    for (row = win_h - 1; row >= 0; row--)
        fwrite(pixels + (size_t)row * win_w * 3, 3, (size_t)win_w, f);
    fclose(f);
    free(pixels);
}

static void dump_pass(int k, int i, Pass *p)
{
    char name[1100];
    float *pixels = malloc(sizeof(float) * 4 * p->w * p->h);
    FILE *f;
    snprintf(name, sizeof name, dump_pattern, k, i);
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, p->w, p->h, GL_RGBA, GL_FLOAT, pixels);
    f = fopen(name, "wb");
    if (!f)
        chain_fail("cannot write", name);
    fwrite(pixels, sizeof(float) * 4, (size_t)p->w * p->h, f);
    fclose(f);
    free(pixels);
}

int run_chain(const char *description)
{
    int argc = 1, i, j, k, max_prev = 0, tex_index = 0;
    char *argv[] = {"cg_host", NULL};
    GLuint textures[64];
    TexInfo prev_info[64], tex_info;
    GLfloat fbo_coords[MAX_PASSES + 1][8];
    unsigned char *zeros;
    GLenum gl_error;
    int last_w = -1, last_h = -1;

    read_description(description);
    glutInit(&argc, argv);
    glutInitDisplayMode(GLUT_RGB | GLUT_DOUBLE);
    glutInitWindowSize(win_w, win_h);
    glutCreateWindow("cg_host chain");

    /* gl_cg_init */
    ctx = cgCreateContext();
    check_cg_chain("creating the Cg context", 1);
    fprof = cgGLGetLatestProfile(CG_GL_FRAGMENT);
    vprof = cgGLGetLatestProfile(CG_GL_VERTEX);
    if (fprof == CG_PROFILE_UNKNOWN || vprof == CG_PROFILE_UNKNOWN)
        chain_fail("no Cg profile for this GL", NULL);
    fprintf(stderr, "cg_host: profiles %s %s\n", cgGetProfileString(vprof),
            cgGetProfileString(fprof));
    cgGLSetOptimalOptions(fprof);
    cgGLSetOptimalOptions(vprof);
    cgGLEnableProfile(fprof);
    cgGLEnableProfile(vprof);
    for (i = 0; i < n_passes; i++)
        compile_pass(&passes[i], passes[i].file, 1);
    if (stock) {
        Pass *s = &passes[n_passes];
        memset(s, 0, sizeof *s);
        compile_pass(s, stock_program, 0);
        cgGLBindProgram(s->fprg);
        cgGLBindProgram(s->vprg);
        base_attribs(s);
        s->mvp = cgGetNamedParameter(s->vprg, "modelViewProj");
    }
    for (i = 1; i <= n_passes; i++)
        program_attributes(i);
    /* gl2_init: one frame texture more than the deepest PREV any pass samples, at least 4 */
    for (i = 0; i < n_passes; i++)
        for (j = 0; j < PREV_TEXTURES; j++)
            if (passes[i].prev[j].tex && j + 1 > max_prev)
                max_prev = j + 1;
    if (n_textures < max_prev + 1)
        n_textures = max_prev + 1;
    if (n_textures > 64)
        chain_fail("too many frame textures", NULL);

    /* LUTs: gl2_load_luts / gl_load_texture_data */
    for (i = 0; i < n_luts; i++) {
        int w, h;
        unsigned char *pixels = read_rgba_pam(luts[i].file, &w, &h);
        glGenTextures(1, &luts[i].tex);
        bind_texture(luts[i].tex, luts[i].wrap, luts[i].mag, luts[i].min);
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        glTexImage2D(GL_TEXTURE_2D, 0, GL_RGBA8, w, h, 0, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
        if (luts[i].mipmap)
            glGenerateMipmap(GL_TEXTURE_2D);
        free(pixels);
    }
    glBindTexture(GL_TEXTURE_2D, 0);

    /* gl2_init_textures: immutable storage, cleared (the empty buffer) */
    zeros = calloc((size_t)tex_w * tex_h, 4);
    glGenTextures(n_textures, textures);
    for (i = 0; i < n_textures; i++) {
        bind_texture(textures[i], tex_wrap, tex_mag, tex_min);
        glTexStorage2D(GL_TEXTURE_2D, 1, GL_RGBA8, tex_w, tex_h);
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, tex_w, tex_h, GL_RGBA, GL_UNSIGNED_BYTE, zeros);
    }
    /* gl2_init_textures_data */
    for (i = 0; i < n_textures; i++) {
        prev_info[i].tex = textures[0];
        prev_info[i].input_size[0] = prev_info[i].tex_size[0] = (float)tex_w;
        prev_info[i].input_size[1] = prev_info[i].tex_size[1] = (float)tex_h;
        memcpy(prev_info[i].coord, tex_coords, sizeof tex_coords);
    }
    for (i = n_textures; i < 64; i++)
        prev_info[i] = prev_info[0];

    /* gl2_create_fbo_texture / gl2_create_fbo_targets */
    for (i = 0; i < n_passes; i++) {
        Pass *p = &passes[i];
        if (!p->fbo)
            continue;
        glGenTextures(1, &p->fbo_tex);
        bind_texture(p->fbo_tex, p->wrap, p->mag, p->min);
        glTexStorage2D(GL_TEXTURE_2D, 1, fbo_internal_format(p->format), p->tw, p->th);
        glGenFramebuffers(1, &p->fbo_id);
        glBindFramebuffer(GL_FRAMEBUFFER, p->fbo_id);
        glFramebufferTexture2D(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_TEXTURE_2D, p->fbo_tex, 0);
        if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE)
            chain_fail("an FBO is incomplete", p->file);
        set_tex_coords(fbo_coords[i], (float)p->w / p->tw, (float)p->h / p->th);
    }
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    glBindTexture(GL_TEXTURE_2D, 0);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_CULL_FACE);
    glDisable(GL_DITHER);
    glDisable(GL_BLEND);

    for (k = 0; k < n_frames; k++) {
        int w, h, fbo_pass = 0;
        unsigned char *pixels = read_rgba_pam(frames[k].file, &w, &h);
        TexInfo fbo_info[MAX_PASSES + 1], feedback_info;
        GLfloat frame_coords[8];
        Pass *first = &passes[0];
        for (i = 0; i < n_passes; i++)
            fbo_pass += passes[i].fbo;
        if (w > tex_w || h > tex_h)
            chain_fail("a frame is larger than the frame texture", frames[k].file);

        /* gl2_frame */
        use_pass(first);
        if (first->fbo) {
            /* gl2_renderchain_start_render */
            glBindFramebuffer(GL_FRAMEBUFFER, first->fbo_id);
            glViewport(0, 0, first->w, first->h);
            glEnable(GL_FRAMEBUFFER_SRGB);
        } else {
            glBindFramebuffer(GL_FRAMEBUFFER, 0);
            glViewport(0, 0, win_w, win_h);
        }
        tex_index = (tex_index + 1) % n_textures;
        glBindTexture(GL_TEXTURE_2D, textures[tex_index]);
        /* gl2_update_input_size: a new size clears the texture first */
        if (w != last_w || h != last_h || k < n_textures) {
            glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
            glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, tex_w, tex_h, GL_RGBA, GL_UNSIGNED_BYTE, zeros);
        }
        last_w = w; last_h = h;
        glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
        glTexSubImage2D(GL_TEXTURE_2D, 0, 0, 0, w, h, GL_RGBA, GL_UNSIGNED_BYTE, pixels);
        free(pixels);
        if (tex_mipmap)
            glGenerateMipmap(GL_TEXTURE_2D);
        set_tex_coords(frame_coords, (float)w / tex_w, (float)h / tex_h);
        tex_info.tex = textures[tex_index];
        tex_info.input_size[0] = (float)w; tex_info.input_size[1] = (float)h;
        tex_info.tex_size[0] = (float)tex_w; tex_info.tex_size[1] = (float)tex_h;
        memcpy(tex_info.coord, frame_coords, sizeof frame_coords);
        feedback_info = tex_info;
        glClear(GL_COLOR_BUFFER_BIT);
        set_params(1, first, w, h, tex_w, tex_h, first->fbo ? first->w : win_w,
                   first->fbo ? first->h : win_h, frames[k].count, &tex_info, prev_info,
                   &feedback_info, NULL, 0);
        set_coords_mvp(first, first->fbo ? vertexes : vertexes_flipped, frame_coords);
        glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
        if (dump_pattern[0] && first->fbo)
            dump_pass(k, 0, first);

        if (fbo_pass) {
            /* gl2_renderchain_render: the FBO passes after the first, then the last pass (or
             * the stock pass) to the back buffer */
            int last = stock ? n_passes : n_passes - 1;
            for (i = 1; i <= last; i++) {
                Pass *p = &passes[i], *src = &passes[i - 1];
                fbo_info[i - 1].tex = src->fbo_tex;
                fbo_info[i - 1].input_size[0] = (float)src->w;
                fbo_info[i - 1].input_size[1] = (float)src->h;
                fbo_info[i - 1].tex_size[0] = (float)src->tw;
                fbo_info[i - 1].tex_size[1] = (float)src->th;
                memcpy(fbo_info[i - 1].coord, fbo_coords[i - 1], sizeof fbo_coords[0]);
                if (i == last)
                    glDisable(GL_FRAMEBUFFER_SRGB);
                glBindFramebuffer(GL_FRAMEBUFFER, i == last ? 0 : p->fbo_id);
                use_pass(p);
                glBindTexture(GL_TEXTURE_2D, src->fbo_tex);
                if (i < n_passes && p->mipmap_input)
                    glGenerateMipmap(GL_TEXTURE_2D);
                glClear(GL_COLOR_BUFFER_BIT);
                if (i == last)
                    glViewport(0, 0, win_w, win_h);
                else
                    glViewport(0, 0, p->w, p->h);
                set_params(i + 1, p, src->w, src->h, src->tw, src->th,
                           i == last ? win_w : p->w, i == last ? win_h : p->h, frames[k].count,
                           &tex_info, prev_info, &feedback_info, fbo_info, i);
                set_coords_mvp(p, i == last ? vertexes_flipped : vertexes, fbo_coords[i - 1]);
                glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
                if (dump_pattern[0] && i != last)
                    dump_pass(k, i, p);
            }
        }
        gl_error = glGetError();
        if (gl_error != GL_NO_ERROR) {
            char code[32];
            snprintf(code, sizeof code, "0x%04x", gl_error);
            chain_fail("OpenGL error", code);
        }
        write_frame(k);
        /* gl2_renderchain_bind_prev_texture */
        memmove(prev_info + 1, prev_info, sizeof(TexInfo) * (n_textures - 1));
        prev_info[0] = tex_info;
        glutSwapBuffers();
    }
    free(zeros);
    cgDestroyContext(ctx);
    return 0;
}
