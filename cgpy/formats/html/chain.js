// cgpy export: the script of a RetroArch chain's page.  Plain JavaScript, no build step.
//
// It reads the document cgpy wrote (cgpy/formats/html/chain.py) and runs the pass chain with
// WebGL2 as cgpy run PRESET.cgp runs it: the input frame in the corner of its zeroed texture,
// each pass drawing its quad into its FBO (or, the last, into the canvas), every size, texture
// coordinate and uniform value as Python computed them.  Only the #pragma parameter values
// (sliders) and IN.frame_count (Play) change here.  window.cgpyPage is the tests' handle.
"use strict";

(function () {
  const doc = JSON.parse(document.getElementById("cgpy-data").textContent);
  const [W, H] = doc.size;
  const page = { doc, error: null, ready: null, draws: 0, frameCount: doc.frame_count,
                 params: {}, formats: [] };
  window.cgpyPage = page;
  for (const p of doc.parameters) page.params[p.name] = p.start;
  for (const pass of doc.passes) for (const u of pass.uniforms) u.value = u.value.map(Number);

  document.querySelector(".bar .sub").textContent =
    "a RetroArch shader preset run with WebGL2 · exported by cgpy export";
  document.getElementById("reset").hidden = true;
  document.querySelector(".hint").textContent =
    doc.passes.length + " pass" + (doc.passes.length > 1 ? "es" : "") + " · input " +
    doc.frame.size.join("×") + " · output " + W + "×" + H;
  document.querySelector(".panel-head h2").textContent = "Parameters";

  const canvas = document.getElementById("canvas");
  canvas.width = W;
  canvas.height = H;
  canvas.style.width = W + "px";
  canvas.style.aspectRatio = W + " / " + H;
  canvas.setAttribute("aria-label", "the preset's output");
  canvas.style.cursor = "default";
  document.getElementById("stage").style.width = "fit-content";

  function fail(title, detail) {
    page.error = title + (detail ? "\n" + detail : "");
    const box = document.getElementById("error");
    box.hidden = false;
    box.textContent = "";
    const strong = document.createElement("strong");
    strong.textContent = title;
    box.append(strong, document.createTextNode(detail || ""));
    box.style.width = Math.max(W, 320) + "px";
    box.style.minHeight = Math.min(H, 240) + "px";
    canvas.hidden = true;
  }

  const gl = canvas.getContext("webgl2", {
    antialias: false, preserveDrawingBuffer: true, alpha: false, depth: false,
  });

  // ------------------------------------------------------------------ WebGL2

  const SETTERS = {};
  if (gl) {
    const f = (fn, n) => ({ fn, n, int: false, matrix: false });
    const i = (fn, n) => ({ fn, n, int: true, matrix: false });
    const m = (fn, n) => ({ fn, n, int: false, matrix: true });
    Object.assign(SETTERS, {
      [gl.FLOAT]: f("uniform1fv", 1), [gl.FLOAT_VEC2]: f("uniform2fv", 2),
      [gl.FLOAT_VEC3]: f("uniform3fv", 3), [gl.FLOAT_VEC4]: f("uniform4fv", 4),
      [gl.INT]: i("uniform1iv", 1), [gl.INT_VEC2]: i("uniform2iv", 2),
      [gl.INT_VEC3]: i("uniform3iv", 3), [gl.INT_VEC4]: i("uniform4iv", 4),
      [gl.BOOL]: i("uniform1iv", 1), [gl.BOOL_VEC2]: i("uniform2iv", 2),
      [gl.BOOL_VEC3]: i("uniform3iv", 3), [gl.BOOL_VEC4]: i("uniform4iv", 4),
      [gl.FLOAT_MAT2]: m("uniformMatrix2fv", 4), [gl.FLOAT_MAT3]: m("uniformMatrix3fv", 9),
      [gl.FLOAT_MAT4]: m("uniformMatrix4fv", 16),
    });
  }

  function compile(type, text, what) {
    const shader = gl.createShader(type);
    gl.shaderSource(shader, text);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
      throw new Error("The browser's WebGL rejects cgpy's GLSL ES for " + what +
                      " (a bug in cgpy, or a limit of this browser):\n" + gl.getShaderInfoLog(shader));
    }
    return shader;
  }

  function buildPass(p) {
    const program = gl.createProgram();
    gl.attachShader(program, compile(gl.VERTEX_SHADER, p.vertex, p.name + ", vertex"));
    gl.attachShader(program, compile(gl.FRAGMENT_SHADER, p.fragment, p.name + ", fragment"));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
      throw new Error("WebGL cannot link " + p.name + ":\n" + gl.getProgramInfoLog(program));
    }
    const active = {};
    const count = gl.getProgramParameter(program, gl.ACTIVE_UNIFORMS);
    for (let k = 0; k < count; k++) {
      const info = gl.getActiveUniform(program, k);
      active[info.name.replace(/\[0\]$/, "")] = {
        type: info.type, size: info.size, location: gl.getUniformLocation(program, info.name),
      };
    }
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    const constants = [];
    for (const a of p.attributes) {
      const loc = gl.getAttribLocation(program, a.name);
      if (loc < 0) continue;
      if (a.array) {
        const data = new Float32Array(p.quad[a.array]);
        const buffer = gl.createBuffer();
        gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
        gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
        gl.enableVertexAttribArray(loc);
        gl.vertexAttribPointer(loc, data.length / 4, gl.FLOAT, false, 0, 0);
      } else {
        constants.push([loc, a.constant]);
      }
    }
    // the quad's two triangles, as cgpy run draws them
    const indices = gl.createBuffer();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, indices);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, new Uint16Array(p.quad.indices), gl.STATIC_DRAW);
    gl.bindVertexArray(null);
    return { p, program, active, vao, constants };
  }

  function sample(tex, s) {
    gl.bindTexture(gl.TEXTURE_2D, tex);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl[s.wrap[0]]);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl[s.wrap[1]]);
    // the runners' filters: a mipmapped texture reads one level a lookup, as RetroArch's GL
    // driver sets it (LINEAR_MIPMAP_NEAREST, or NEAREST_MIPMAP_NEAREST), never trilinear
    const min = gl[s.filter.toUpperCase()];
    const mag = s.filter.startsWith("nearest") ? gl.NEAREST : gl.LINEAR;
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, min);
    gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, mag);
  }

  function decode(png, what) {
    return new Promise((resolve, reject) => {
      const image = new Image();
      image.onload = () => resolve(image);
      image.onerror = () => reject(new Error("cannot decode " + what));
      image.src = "data:image/png;base64," + png;
    });
  }

  // an image uploaded as cgpy run uploads it: its top row at t = 0 (no flip), into the
  // corner of a zeroed texture of size [tw, th]
  async function imageTexture(png, size, texSize, sampling, what) {
    const image = await decode(png, what);
    const tex = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, tex);
    gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
    gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
    gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, texSize[0], texSize[1], 0, gl.RGBA,
                  gl.UNSIGNED_BYTE, null);
    gl.texSubImage2D(gl.TEXTURE_2D, 0, 0, 0, size[0], size[1], gl.RGBA, gl.UNSIGNED_BYTE, image);
    sample(tex, sampling);
    if (sampling.filter.includes("mipmap")) gl.generateMipmap(gl.TEXTURE_2D);
    return tex;
  }

  // the driver's frame texture 0 before any frame reaches it (PREV .. PREV6 on the first
  // frames): never written, zero (WebGL2 zero-fills a texture made without data)
  function emptyTexture(texSize, sampling) {
    const tex = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, tex);
    gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, texSize[0], texSize[1], 0, gl.RGBA,
                  gl.UNSIGNED_BYTE, null);
    sample(tex, sampling);
    if (sampling.filter.includes("mipmap")) gl.generateMipmap(gl.TEXTURE_2D);
    return tex;
  }

  const notes = doc.notes.slice();

  function makeFbo(f) {
    const floatOk = !!gl.getExtension("EXT_color_buffer_float");
    const floatLinear = !!gl.getExtension("OES_texture_float_linear");
    let internal = gl.RGBA8, type = gl.UNSIGNED_BYTE, format = "RGBA8";
    if (f.format === "srgb") {
      internal = gl.SRGB8_ALPHA8;
      format = "SRGB8_ALPHA8";
    } else if (f.format === "float") {
      if (!floatOk) {
        notes.push("This browser's WebGL2 cannot draw into float textures " +
                   "(no EXT_color_buffer_float): the output of pass " + f.pass +
                   " is RGBA8, clamped to 0..1, not RGBA32F as in cgpy run.");
      } else if (f.sampling.filter !== "nearest" && !floatLinear) {
        internal = gl.RGBA16F;
        type = gl.HALF_FLOAT;
        format = "RGBA16F";
        notes.push("This browser's WebGL2 cannot filter 32-bit float textures " +
                   "(no OES_texture_float_linear): the output of pass " + f.pass +
                   " is RGBA16F, with half floats' precision.");
      } else {
        internal = gl.RGBA32F;
        type = gl.FLOAT;
        format = "RGBA32F";
      }
    }
    const tex = gl.createTexture();
    gl.bindTexture(gl.TEXTURE_2D, tex);
    gl.texImage2D(gl.TEXTURE_2D, 0, internal, f.size[0], f.size[1], 0, gl.RGBA, type, null);
    sample(tex, f.sampling);
    const fb = gl.createFramebuffer();
    gl.bindFramebuffer(gl.FRAMEBUFFER, fb);
    gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, tex, 0);
    const status = gl.checkFramebufferStatus(gl.FRAMEBUFFER);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    if (status !== gl.FRAMEBUFFER_COMPLETE) {
      throw new Error("WebGL2 cannot draw into the " + format + " framebuffer of pass " +
                      f.pass + " (status 0x" + status.toString(16) + ")");
    }
    page.formats.push(format);
    return { f, tex, fb };
  }

  let built = [], fbos = [], textures = {};

  function upload(b) {
    for (const u of b.p.uniforms) {
      const slot = b.active[u.name];
      if (!slot) continue; // optimised away by the GLSL compiler
      const setter = SETTERS[slot.type];
      if (!setter) continue;
      let value = u.value;
      if (u.param !== undefined) value = [page.params[u.param]];
      if (u.frame_count_mod !== undefined) {
        const mod = u.frame_count_mod;
        value = [mod ? page.frameCount % mod : page.frameCount];
      }
      const want = setter.n * slot.size;
      const data = (setter.int ? Int32Array : Float32Array).from(value.slice(0, want));
      if (data.length < want) continue;
      if (setter.matrix) gl[setter.fn](slot.location, false, data);
      else gl[setter.fn](slot.location, data);
    }
    let unit = 0;
    for (const s of b.p.samplers) {
      const slot = b.active[s.name];
      if (!slot) continue;
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(gl.TEXTURE_2D, textures[s.texture]);
      gl.uniform1i(slot.location, unit);
      unit += 1;
    }
  }

  function draw() {
    if (!gl || page.error) return;
    gl.disable(gl.CULL_FACE);
    gl.disable(gl.BLEND);
    gl.disable(gl.DEPTH_TEST);
    for (const b of built) {
      const target = b.p.fbo === null ? null : fbos[b.p.fbo];
      gl.bindFramebuffer(gl.FRAMEBUFFER, target ? target.fb : null);
      // the whole FBO, transparent black (its empty texels read so); the canvas opaque black
      if (target) gl.clearColor(0, 0, 0, 0); else gl.clearColor(0, 0, 0, 1);
      gl.clear(gl.COLOR_BUFFER_BIT);
      gl.viewport(0, 0, b.p.output[0], b.p.output[1]);
      gl.useProgram(b.program);
      upload(b);
      for (const [loc, value] of b.constants) {
        gl.disableVertexAttribArray(loc);
        gl.vertexAttrib4fv(loc, value);
      }
      gl.bindVertexArray(b.vao);
      gl.drawElements(gl.TRIANGLES, b.p.quad.indices.length, gl.UNSIGNED_SHORT, 0);
      gl.bindVertexArray(null);
      if (target && target.f.sampling.filter.includes("mipmap")) {
        gl.bindTexture(gl.TEXTURE_2D, target.tex);
        gl.generateMipmap(gl.TEXTURE_2D);
      }
      for (let u = 0; u < 16; u++) {
        gl.activeTexture(gl.TEXTURE0 + u);
        gl.bindTexture(gl.TEXTURE_2D, null);
      }
    }
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    page.draws += 1;
  }
  page.draw = draw;

  let pending = false;
  function redraw() {
    updateStatus();
    if (pending) return;
    pending = true;
    requestAnimationFrame(() => {
      pending = false;
      draw();
    });
  }
  page.redraw = redraw;

  // the canvas as base64 RGBA, bottom row first (as cgpy run's image before it is flipped)
  page.pixels = function () {
    draw();
    const out = new Uint8Array(W * H * 4);
    gl.readPixels(0, 0, W, H, gl.RGBA, gl.UNSIGNED_BYTE, out);
    let text = "";
    for (let k = 0; k < out.length; k += 0x8000) {
      text += String.fromCharCode.apply(null, out.subarray(k, k + 0x8000));
    }
    return btoa(text);
  };

  // ------------------------------------------------------------------ the page around it

  const fmt = (x) => String(Math.round(x * 10000) / 10000);

  function updateStatus() {
    document.getElementById("frame").textContent = "IN.frame_count " + page.frameCount;
    const parts = ["cgpy run", doc.preset, ...doc.run];
    if (page.frameCount !== 0) parts.push("--frame-count " + page.frameCount);
    for (const p of doc.parameters) {
      if (page.params[p.name] !== p.start || p.start !== p.default) {
        parts.push("--param " + p.name + "=" + fmt(page.params[p.name]));
      }
    }
    document.getElementById("command").textContent = parts.join(" ");
  }

  const play = document.getElementById("play");
  play.hidden = false;
  let timer = null;
  play.addEventListener("click", () => {
    if (timer) {
      clearInterval(timer);
      timer = null;
      play.textContent = "Play";
      return;
    }
    play.textContent = "Pause";
    timer = setInterval(() => { page.frameCount += 1; redraw(); }, 1000 / 60);
  });

  function buildControls() {
    const box = document.getElementById("controls");
    const resetters = [];
    for (const p of doc.parameters) {
      const name = document.createElement("div");
      name.className = "name";
      name.textContent = p.name;
      const note = document.createElement("small");
      note.textContent = p.label + " · default " + fmt(p.default);
      name.append(note);
      const row = document.createElement("div");
      row.className = "row";
      const range = document.createElement("input");
      range.type = "range";
      range.min = p.min;
      range.max = p.max;
      range.step = p.step;
      range.value = p.start;
      range.dataset.param = p.name;
      range.setAttribute("aria-label", p.name);
      const number = document.createElement("input");
      number.type = "number";
      number.step = p.step;
      number.value = p.start;
      const set = (value, from) => {
        if (!Number.isFinite(value)) return;
        page.params[p.name] = value;
        if (from !== range) range.value = value;
        if (from !== number) number.value = fmt(value);
        redraw();
      };
      range.addEventListener("input", () => set(Number(range.value), range));
      number.addEventListener("change", () => set(Number(number.value), number));
      resetters.push(() => { page.params[p.name] = p.start; range.value = p.start;
                             number.value = p.start; });
      row.append(range, number);
      box.append(name, row);
    }
    if (!doc.parameters.length) {
      const empty = document.createElement("div");
      empty.className = "empty";
      empty.textContent = "The passes declare no #pragma parameter.";
      box.append(empty);
    }
    document.getElementById("reset-values").addEventListener("click", () => {
      for (const r of resetters) r();
      page.frameCount = doc.frame_count;
      redraw();
    });
    // the chain, pass by pass
    const chain = document.createElement("div");
    chain.className = "empty chain";
    const lines = doc.passes.map((p) => {
      const to = p.fbo === null ? "canvas" : "FBO " + doc.fbos[p.fbo].size.join("×") + " " +
        doc.fbos[p.fbo].format;
      return p.name + ": " + p.input.join("×") + " → " + p.output.join("×") + " (" + to + ")";
    });
    for (const l of doc.luts) lines.push("texture " + l.name + ": " + l.file + ", " +
                                         l.size.join("×") + ", " + l.sampling.filter);
    chain.textContent = lines.join("\n");
    chain.style.whiteSpace = "pre-wrap";
    box.append(chain);
  }

  function showNotes() {
    const box = document.getElementById("controls");
    const list = document.createElement("ul");
    list.id = "notes";
    list.className = "empty notes";
    for (const n of [doc.history, ...notes]) {
      const item = document.createElement("li");
      item.textContent = n;
      list.append(item);
    }
    box.append(list);
  }

  function buildSources() {
    const tabs = document.getElementById("tabs");
    const pre = document.getElementById("source");
    const items = doc.sources.map((s) => ({ label: s.name, text: s.text }));
    doc.passes.forEach((p, k) => {
      items.push({ label: "pass " + k + " vertex · GLSL ES", text: p.vertex });
      items.push({ label: "pass " + k + " fragment · GLSL ES", text: p.fragment });
    });
    const buttons = items.map((item, k) => {
      const b = document.createElement("button");
      b.type = "button";
      b.setAttribute("role", "tab");
      b.textContent = item.label;
      b.addEventListener("click", () => show(k));
      tabs.append(b);
      return b;
    });
    function show(k) {
      buttons.forEach((b, j) => b.setAttribute("aria-selected", String(j === k)));
      pre.textContent = items[k].text;
      pre.scrollTop = 0;
    }
    show(items.length > 1 ? 1 : 0); // the first pass's Cg: where the work is
  }

  buildControls();
  buildSources();
  updateStatus();

  if (!gl) {
    fail(
      "This page needs WebGL2, and this browser does not offer it.",
      "The preset's Cg passes are translated to GLSL ES 3.00, which only WebGL2 runs. Try a " +
      "current Firefox, Chrome, Edge or Safari, and check that hardware acceleration (or " +
      "WebGL) is not turned off. The sources and parameters are still shown here, and " +
      "\"cgpy run\" runs the same preset on the command line.",
    );
    showNotes();
    page.ready = Promise.resolve(false);
  } else {
    const info = gl.getExtension("WEBGL_debug_renderer_info");
    document.getElementById("renderer").textContent = "WebGL2 on " +
      (info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER));
    page.ready = (async () => {
      try {
        const fr = doc.frame;
        textures.frame = await imageTexture(fr.png, fr.size, fr.texture_size, fr.sampling,
                                            "the input frame");
        textures.empty = emptyTexture(fr.texture_size, fr.sampling);
        for (const l of doc.luts) {
          textures["lut:" + l.name] = await imageTexture(l.png, l.size, l.size, l.sampling,
                                                         "texture " + l.name);
        }
        fbos = doc.fbos.map(makeFbo);
        fbos.forEach((f, k) => { textures["fbo:" + k] = f.tex; });
        built = doc.passes.map(buildPass);
        showNotes();
        draw();
        return true;
      } catch (e) {
        showNotes();
        fail("The preset cannot be run here.", String(e.message || e));
        return false;
      }
    })();
  }
})();
