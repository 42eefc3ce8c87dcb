/* The GL input and output the Cg-runtime hosts share (cg_host.c, cg_effect.c): one vertex
 * attribute sent by its Cg semantic, and the framebuffer's colour (a PPM, top row first) and
 * depth (raw floats) written out.  Included after the host's own fail(), which it calls. */

static void send_attribute(const char *semantic, const float *v, int k)
{
    float a[4] = {0, 0, 0, 1};
    int i;
    for (i = 0; i < k && i < 4; i++)
        a[i] = v[i];
    if (!strncmp(semantic, "TEXCOORD", 8))
        glMultiTexCoord4fv(GL_TEXTURE0 + atoi(semantic + 8), a);
    else if (!strcmp(semantic, "NORMAL"))
        glNormal3fv(a);
    else if (!strcmp(semantic, "COLOR0"))
        glColor4fv(a);
    else if (!strcmp(semantic, "COLOR1"))
        glSecondaryColor3fv(a);
    else if (!strcmp(semantic, "TANGENT"))
        glVertexAttrib4fvARB(14, a);
    else if (!strcmp(semantic, "BINORMAL"))
        glVertexAttrib4fvARB(15, a);
    else if (!strncmp(semantic, "ATTR", 4))
        glVertexAttrib4fvARB(atoi(semantic + 4), a);
    else
        usage("attribute semantic must be NORMAL, COLOR0/1, TEXCOORDn, TANGENT, BINORMAL or ATTRn");
}

static void write_ppm(const char *file, int w, int h)
{
    unsigned char *pixels = malloc((size_t)w * h * 3);
    FILE *f;
    int row;
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadBuffer(GL_BACK);
    glReadPixels(0, 0, w, h, GL_RGB, GL_UNSIGNED_BYTE, pixels);
    f = fopen(file, "wb");
    if (!f)
        fail("cannot write", file);
    fprintf(f, "P6\n%d %d\n255\n", w, h);
    for (row = h - 1; row >= 0; row--)
        fwrite(pixels + (size_t)row * w * 3, 3, (size_t)w, f);
    fclose(f);
    free(pixels);
}

static void write_depth(const char *file, int w, int h)
{
    float *depth = malloc(sizeof(float) * w * h);
    FILE *f;
    glPixelStorei(GL_PACK_ALIGNMENT, 1);
    glReadPixels(0, 0, w, h, GL_DEPTH_COMPONENT, GL_FLOAT, depth);
    f = fopen(file, "wb");
    if (!f)
        fail("cannot write", file);
    fwrite(depth, sizeof(float), (size_t)w * h, f);
    fclose(f);
    free(depth);
}
