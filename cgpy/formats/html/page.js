// cgpy export: the page's script.  Plain JavaScript, no build step, nothing fetched.
//
// It reads the document cgpy wrote (the <script id="cgpy-data"> element; see
// cgpy/formats/html/document.py), computes the OpenGL state matrices from the camera exactly
// as cgpy/runtime/host/state.py does (gluPerspective, gluLookAt, glRotatef; then
// cgGLSetStateMatrixParameter's transpose / inverse), and draws each pass with WebGL2 the way
// cgpy's GPU runner draws: depth test LESS, no culling, no blending, the canvas the exported
// size.  window.cgpyPage is what the tests (and a curious reader) can call.
"use strict";

(function () {
  const doc = JSON.parse(document.getElementById("cgpy-data").textContent);
  const [W, H] = doc.size;

  // ------------------------------------------------------------------ matrices
  // 4x4 matrices are arrays of 16 numbers, row by row: m[4 * r + c] is row r, column c
  // (mathematical order, M v transforms a column vector), as the NumPy arrays of state.py.

  function identity() {
    return [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  }

  function multiply(a, b) {
    const m = new Array(16).fill(0);
    for (let r = 0; r < 4; r++) {
      for (let c = 0; c < 4; c++) {
        let s = 0;
        for (let k = 0; k < 4; k++) s += a[4 * r + k] * b[4 * k + c];
        m[4 * r + c] = s;
      }
    }
    return m;
  }

  const radians = (deg) => deg * (Math.PI / 180);

  function perspective(fovy, aspect, near, far) {
    const f = 1 / Math.tan(radians(fovy) / 2);
    const m = new Array(16).fill(0);
    m[0] = f / aspect;
    m[5] = f;
    m[10] = (far + near) / (near - far);
    m[11] = (2 * far * near) / (near - far);
    m[14] = -1;
    return m;
  }

  function translate(x, y, z) {
    const m = identity();
    m[3] = x;
    m[7] = y;
    m[11] = z;
    return m;
  }

  const cross = (a, b) => [
    a[1] * b[2] - a[2] * b[1],
    a[2] * b[0] - a[0] * b[2],
    a[0] * b[1] - a[1] * b[0],
  ];
  const length = (v) => Math.sqrt(v.reduce((s, x) => s + x * x, 0));
  const scaled = (v, k) => v.map((x) => x * k);

  function lookAt(eye, center, up) {
    let f = [center[0] - eye[0], center[1] - eye[1], center[2] - eye[2]];
    f = scaled(f, 1 / length(f));
    let s = cross(f, up);
    s = scaled(s, 1 / length(s));
    const u = cross(s, f);
    const m = [s[0], s[1], s[2], 0, u[0], u[1], u[2], 0, -f[0], -f[1], -f[2], 0, 0, 0, 0, 1];
    return multiply(m, translate(-eye[0], -eye[1], -eye[2]));
  }

  function rotate(angle, ax, ay, az) {
    const n = Math.sqrt(ax * ax + ay * ay + az * az);
    if (n === 0) return identity();
    const x = ax / n, y = ay / n, z = az / n;
    const c = Math.cos(radians(angle)), s = Math.sin(radians(angle)), k = 1 - c;
    return [
      x * x * k + c, x * y * k - z * s, x * z * k + y * s, 0,
      y * x * k + z * s, y * y * k + c, y * z * k - x * s, 0,
      x * z * k - y * s, y * z * k + x * s, z * z * k + c, 0,
      0, 0, 0, 1,
    ];
  }

  function transpose(m) {
    const t = new Array(16);
    for (let r = 0; r < 4; r++) for (let c = 0; c < 4; c++) t[4 * c + r] = m[4 * r + c];
    return t;
  }

  function inverse(m) {
    // Gauss-Jordan elimination with partial pivoting (as LU-based numpy.linalg.inv, to the
    // last bits or so; the page uploads float32 anyway)
    const a = m.slice(), inv = identity();
    for (let col = 0; col < 4; col++) {
      let pivot = col;
      for (let r = col + 1; r < 4; r++) {
        if (Math.abs(a[4 * r + col]) > Math.abs(a[4 * pivot + col])) pivot = r;
      }
      if (a[4 * pivot + col] === 0) return new Array(16).fill(NaN); // singular
      if (pivot !== col) {
        for (let c = 0; c < 4; c++) {
          [a[4 * col + c], a[4 * pivot + c]] = [a[4 * pivot + c], a[4 * col + c]];
          [inv[4 * col + c], inv[4 * pivot + c]] = [inv[4 * pivot + c], inv[4 * col + c]];
        }
      }
      const p = a[4 * col + col];
      for (let c = 0; c < 4; c++) {
        a[4 * col + c] /= p;
        inv[4 * col + c] /= p;
      }
      for (let r = 0; r < 4; r++) {
        if (r === col) continue;
        const k = a[4 * r + col];
        if (k === 0) continue;
        for (let c = 0; c < 4; c++) {
          a[4 * r + c] -= k * a[4 * col + c];
          inv[4 * r + c] -= k * inv[4 * col + c];
        }
      }
    }
    return inv;
  }

  // GLState.from_camera: PROJECTION = gluPerspective(fov, w/h, near, far); MODELVIEW =
  // gluLookAt(eye, center, up) * glRotatef(rotate_y, 0,1,0) * glRotatef(rotate_x, 1,0,0)
  function glState(camera, width, height) {
    const projection = perspective(camera.fov, width / height, camera.near, camera.far);
    const view = lookAt(camera.eye, camera.center, camera.up);
    const world = multiply(rotate(camera.rotate_y, 0, 1, 0), rotate(camera.rotate_x, 1, 0, 0));
    const modelview = multiply(view, world);
    return { modelview, projection, texture: identity(), world, view };
  }

  function stateMatrix(state, plan) {
    let m;
    if (plan.matrix === "MODELVIEW") m = state.modelview;
    else if (plan.matrix === "PROJECTION") m = state.projection;
    else if (plan.matrix === "TEXTURE") m = state.texture; // every unit: identity, as cgpy run
    // an effect's SAS matrices (cgpy/runtime/host/sas.py): World, View and their products
    else if (plan.matrix === "SAS_WORLD") m = state.world;
    else if (plan.matrix === "SAS_VIEW") m = state.view;
    else if (plan.matrix === "SAS_PROJECTION") m = state.projection;
    else if (plan.matrix === "SAS_WORLDVIEW") m = state.modelview;
    else if (plan.matrix === "SAS_VIEWPROJECTION") m = multiply(state.projection, state.view);
    else m = multiply(state.projection, state.modelview);
    if (plan.xform === "TRANSPOSE") return transpose(m);
    if (plan.xform === "INVERSE") return inverse(m);
    if (plan.xform === "INVERSE_TRANSPOSE") return transpose(inverse(m));
    return m.slice();
  }

  // the rows and columns of the state matrix a uniform takes, flat, row by row
  function stateValue(state, plan) {
    const m = stateMatrix(state, plan);
    const out = [];
    for (let r = plan.row; r < plan.row + plan.rows; r++) {
      for (let c = 0; c < plan.cols; c++) out.push(m[4 * r + c]);
    }
    return out;
  }

  // animation.py's orbit: a vector turned counter-clockwise about z
  function orbit(v, degrees) {
    const c = Math.cos(radians(degrees)), s = Math.sin(radians(degrees));
    const out = v.slice();
    out[0] = c * v[0] - s * v[1];
    out[1] = s * v[0] + c * v[1];
    return out;
  }

  function normalized(v) {
    const n = length(v);
    return n === 0 ? v.slice() : v.map((x) => x / n);
  }

  // ------------------------------------------------------------------ state of the page

  const exportedCamera = () => JSON.parse(JSON.stringify(doc.camera));
  const page = {
    doc,
    camera: exportedCamera(),
    frame: 0,
    error: null,
    ready: null,
    draws: 0,
  };
  window.cgpyPage = page;
  for (const p of doc.passes) {
    for (const u of p.uniforms) {
      // JSON has no NaN or infinity: cgpy writes those as strings, Number() reads them back
      u.value = u.value.map(Number);
      if (u.start) u.start = u.start.map(Number);
      u.current = (u.start || u.value).slice();
    }
  }
  // an effect's passes that read one parameter share its value (and its one control)
  const shared = {};
  const controlled = [];
  for (const p of doc.passes) {
    for (const u of p.uniforms) {
      const key = u.param || u.name;
      if (u.param && shared[key]) { u.current = shared[key].current; continue; }
      if (doc.passes.length > 1 && !u.param && !u.state) continue; // a fixed compile argument
      shared[key] = u;
      controlled.push(u);
    }
  }
  const allSamplers = [];
  for (const p of doc.passes) {
    for (const s of p.samplers) if (!allSamplers.some((t) => t.name === s.name)) allSamplers.push(s);
  }

  function frameCamera() {
    const cam = Object.assign({}, page.camera);
    cam.rotate_y = cam.rotate_y + doc.animation.spin * page.frame;
    return cam;
  }

  // the value a uniform gets now: a state matrix of the camera, or the control's value
  // (turned for --orbit-light, normalised for --normalize), or the exported value
  function uniformValue(u, state) {
    if (u.state) return stateValue(state, u.state);
    let v = u.current;
    if (u.orbit && doc.animation.frames > 1) {
      v = orbit(v, (360 * page.frame) / doc.animation.frames);
    }
    if (u.normalize) v = normalized(v);
    return v;
  }

  page.stateValues = function (camera) {
    const state = glState(camera || frameCamera(), W, H);
    const out = {};
    for (const p of doc.passes) {
      for (const u of p.uniforms) if (u.state) out[u.name] = stateValue(state, u.state);
    }
    return out;
  };

  // ------------------------------------------------------------------ WebGL2

  const canvas = document.getElementById("canvas");
  canvas.width = W;
  canvas.height = H;
  canvas.style.width = W + "px";
  canvas.style.aspectRatio = W + " / " + H;

  function fail(title, detail) {
    page.error = title + (detail ? "\n" + detail : "");
    const box = document.getElementById("error");
    box.hidden = false;
    box.textContent = "";
    const strong = document.createElement("strong");
    strong.textContent = title;
    box.append(strong, document.createTextNode(detail || ""));
    box.style.width = W + "px";
    box.style.minHeight = Math.min(H, 240) + "px";
    canvas.hidden = true;
  }

  const gl = canvas.getContext("webgl2", {
    antialias: false, // cgpy run draws one sample per pixel
    preserveDrawingBuffer: true, // screenshots and read-back see the last frame
    alpha: false, // the canvas is opaque: the picture is the colour cgpy run writes
    depth: true,
    stencil: true, // an effect's passes may test the stencil
  });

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
      [gl.FLOAT_MAT2x3]: m("uniformMatrix2x3fv", 6), [gl.FLOAT_MAT2x4]: m("uniformMatrix2x4fv", 8),
      [gl.FLOAT_MAT3x2]: m("uniformMatrix3x2fv", 6), [gl.FLOAT_MAT3x4]: m("uniformMatrix3x4fv", 12),
      [gl.FLOAT_MAT4x2]: m("uniformMatrix4x2fv", 8), [gl.FLOAT_MAT4x3]: m("uniformMatrix4x3fv", 12),
    });
  }

  function compile(type, text, what) {
    const shader = gl.createShader(type);
    gl.shaderSource(shader, text);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
      throw new Error(
        "The browser's WebGL rejects cgpy's GLSL ES for the " + what + " program " +
        "(a bug in cgpy, or a limit of this browser):\n" + gl.getShaderInfoLog(shader),
      );
    }
    return shader;
  }

  function buildPass(p) {
    const program = gl.createProgram();
    gl.attachShader(program, compile(gl.VERTEX_SHADER, p.vertex, "vertex"));
    gl.attachShader(program, compile(gl.FRAGMENT_SHADER, p.fragment, "fragment"));
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
      throw new Error("WebGL cannot link cgpy's GLSL ES programs:\n" + gl.getProgramInfoLog(program));
    }
    // the active uniforms by name (arrays as their first element's name without "[0]")
    const active = {};
    const count = gl.getProgramParameter(program, gl.ACTIVE_UNIFORMS);
    for (let k = 0; k < count; k++) {
      const info = gl.getActiveUniform(program, k);
      const name = info.name.replace(/\[0\]$/, "");
      active[name] = { type: info.type, size: info.size,
                       location: gl.getUniformLocation(program, info.name) };
    }
    // the mesh: one buffer per array, the indices, and a vertex array object
    const vao = gl.createVertexArray();
    gl.bindVertexArray(vao);
    const constants = [];
    for (const a of p.attributes) {
      const loc = gl.getAttribLocation(program, a.name);
      if (loc < 0) continue; // optimised away
      if (a.array) {
        const array = doc.mesh.arrays[a.array];
        const buffer = gl.createBuffer();
        gl.bindBuffer(gl.ARRAY_BUFFER, buffer);
        gl.bufferData(gl.ARRAY_BUFFER, new Float32Array(bytes(array.data).buffer), gl.STATIC_DRAW);
        gl.enableVertexAttribArray(loc);
        gl.vertexAttribPointer(loc, array.size, gl.FLOAT, false, 0, 0);
      } else {
        constants.push([loc, a.constant]); // OpenGL's current value, as cgpy run gives it
      }
    }
    const indices = gl.createBuffer();
    gl.bindBuffer(gl.ELEMENT_ARRAY_BUFFER, indices);
    gl.bufferData(gl.ELEMENT_ARRAY_BUFFER, new Uint32Array(bytes(doc.mesh.indices).buffer),
                  gl.STATIC_DRAW);
    gl.bindVertexArray(null);
    return { p, program, active, vao, constants };
  }

  function bytes(b64) {
    const text = atob(b64);
    const out = new Uint8Array(text.length);
    for (let k = 0; k < text.length; k++) out[k] = text.charCodeAt(k);
    return out;
  }

  function loadTexture(t) {
    return new Promise((resolve, reject) => {
      const image = new Image();
      image.onload = () => {
        const tex = gl.createTexture();
        gl.bindTexture(gl.TEXTURE_2D, tex);
        // the PNG's top row first; cgpy run uploads the bottom row first (t = 0)
        gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, true);
        gl.pixelStorei(gl.UNPACK_PREMULTIPLY_ALPHA_WEBGL, false);
        gl.pixelStorei(gl.UNPACK_COLORSPACE_CONVERSION_WEBGL, gl.NONE);
        gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, gl.RGBA, gl.UNSIGNED_BYTE, image);
        gl.pixelStorei(gl.UNPACK_FLIP_Y_WEBGL, false);
        gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_S, gl.REPEAT);
        gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_WRAP_T, gl.REPEAT);
        let min = gl.LINEAR, mag = gl.LINEAR;
        if (t.filter === "nearest") min = mag = gl.NEAREST;
        if (t.filter === "mipmap") {
          gl.generateMipmap(gl.TEXTURE_2D);
          min = gl.LINEAR_MIPMAP_LINEAR;
        }
        gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, min);
        gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, mag);
        resolve(tex);
      };
      image.onerror = () => reject(new Error("cannot decode the texture " + t.name));
      image.src = "data:image/png;base64," + t.png;
    });
  }

  let built = [], textures = [], black = null;

  function upload(b, state) {
    const gl_ = gl;
    for (const u of b.p.uniforms) {
      const slot = b.active[u.name];
      if (!slot) continue; // optimised away by the GLSL compiler
      const setter = SETTERS[slot.type];
      if (!setter) continue;
      const value = uniformValue(u, state);
      const want = setter.n * slot.size;
      const data = (setter.int ? Int32Array : Float32Array).from(value.slice(0, want));
      if (data.length < want) continue;
      if (setter.matrix) gl_[setter.fn](slot.location, false, data);
      else gl_[setter.fn](slot.location, data);
    }
    let unit = 0;
    for (const s of b.p.samplers) {
      const slot = b.active[s.name];
      if (!slot) continue;
      gl.activeTexture(gl.TEXTURE0 + unit);
      gl.bindTexture(gl.TEXTURE_2D, s.texture === null ? black : textures[s.texture]);
      gl.uniform1i(slot.location, unit);
      unit += 1;
    }
  }

  // a CgFX pass's RenderState (cgpy/runtime/host/render_state.py) with WebGL2 calls, as
  // cgpy/runtime/gpu/glstate.py applies it; none: the scene's depth test LESS
  const GLNAME = (name) => gl[name];
  function applyState(s) {
    const on = (cap, flag) => (flag ? gl.enable(cap) : gl.disable(cap));
    if (!s) {
      gl.disable(gl.CULL_FACE); gl.disable(gl.BLEND); gl.disable(gl.STENCIL_TEST);
      gl.disable(gl.POLYGON_OFFSET_FILL); gl.enable(gl.DEPTH_TEST);
      gl.depthFunc(gl.LESS); gl.depthMask(true); gl.colorMask(true, true, true, true);
      return;
    }
    on(gl.DEPTH_TEST, s.depth_test);
    gl.depthFunc(GLNAME(s.depth_func));
    gl.depthMask(s.depth_mask);
    on(gl.CULL_FACE, s.cull_face);
    gl.cullFace(GLNAME(s.cull_mode));
    gl.frontFace(GLNAME(s.front_face));
    on(gl.BLEND, s.blend);
    gl.blendFuncSeparate(...s.blend_func.map(GLNAME));
    gl.blendEquationSeparate(...s.blend_equation.map((e) => GLNAME(e === "MIN" || e === "MAX" ? e : "FUNC_" + e)));
    gl.blendColor(...s.blend_color);
    gl.colorMask(...s.color_mask);
    on(gl.POLYGON_OFFSET_FILL, s.polygon_offset_fill);
    gl.polygonOffset(s.polygon_offset[0], s.polygon_offset[1]);
    on(gl.STENCIL_TEST, s.stencil_test);
    for (const [face, f] of [[gl.FRONT, s.stencil_front], [gl.BACK, s.stencil_back]]) {
      gl.stencilFuncSeparate(face, GLNAME(f.func), f.ref, f.mask);
      gl.stencilMaskSeparate(face, f.write_mask);
      gl.stencilOpSeparate(face, GLNAME(f.fail), GLNAME(f.depth_fail), GLNAME(f.depth_pass));
    }
  }

  function draw() {
    if (!gl || page.error) return;
    const state = glState(frameCamera(), W, H);
    gl.bindFramebuffer(gl.FRAMEBUFFER, null);
    gl.viewport(0, 0, W, H);
    gl.disable(gl.CULL_FACE);
    gl.disable(gl.BLEND);
    gl.enable(gl.DEPTH_TEST);
    gl.depthFunc(gl.LESS);
    gl.depthMask(true);
    gl.clearColor(doc.clear[0], doc.clear[1], doc.clear[2], 1);
    gl.clearDepth(1);
    gl.colorMask(true, true, true, true);
    gl.stencilMask(0xff);
    gl.clearStencil(0);
    gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT | gl.STENCIL_BUFFER_BIT);
    for (const b of built) {
      gl.useProgram(b.program);
      upload(b, state);
      for (const [loc, value] of b.constants) {
        gl.disableVertexAttribArray(loc);
        gl.vertexAttrib4fv(loc, value);
      }
      applyState(b.p.state);
      gl.bindVertexArray(b.vao);
      gl.drawElements(gl.TRIANGLES, doc.mesh.count, gl.UNSIGNED_INT, 0);
      gl.bindVertexArray(null);
    }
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

  // ------------------------------------------------------------------ orbit: drag, touch, wheel

  const pointers = new Map();
  let pinch = 0;

  function zoom(factor) {
    const c = page.camera.center, e = page.camera.eye;
    page.camera.eye = e.map((x, k) => c[k] + (x - c[k]) * factor);
    redraw();
  }

  canvas.addEventListener("pointerdown", (ev) => {
    canvas.setPointerCapture(ev.pointerId);
    pointers.set(ev.pointerId, [ev.clientX, ev.clientY]);
    canvas.classList.add("dragging");
    if (pointers.size === 2) {
      const [a, b] = [...pointers.values()];
      pinch = Math.hypot(a[0] - b[0], a[1] - b[1]);
    }
  });
  canvas.addEventListener("pointermove", (ev) => {
    const last = pointers.get(ev.pointerId);
    if (!last) return;
    const now = [ev.clientX, ev.clientY];
    pointers.set(ev.pointerId, now);
    if (pointers.size === 1) {
      // half a degree per CSS pixel: across a 512-pixel canvas, about 256 degrees
      page.camera.rotate_y += (now[0] - last[0]) * 0.5;
      page.camera.rotate_x += (now[1] - last[1]) * 0.5;
      redraw();
    } else if (pointers.size === 2) {
      const [a, b] = [...pointers.values()];
      const d = Math.hypot(a[0] - b[0], a[1] - b[1]);
      if (pinch > 0 && d > 0) zoom(pinch / d);
      pinch = d;
    }
  });
  const release = (ev) => {
    pointers.delete(ev.pointerId);
    if (pointers.size === 0) canvas.classList.remove("dragging");
    pinch = 0;
  };
  canvas.addEventListener("pointerup", release);
  canvas.addEventListener("pointercancel", release);
  canvas.addEventListener("wheel", (ev) => {
    ev.preventDefault();
    zoom(Math.exp(ev.deltaY * 0.001));
  }, { passive: false });

  document.getElementById("reset").addEventListener("click", () => {
    page.camera = exportedCamera();
    page.frame = 0;
    redraw();
  });

  // ------------------------------------------------------------------ animation

  const play = document.getElementById("play");
  let timer = null;
  if (doc.animation.frames > 1) {
    play.hidden = false;
    play.addEventListener("click", () => {
      if (timer) {
        clearInterval(timer);
        timer = null;
        play.textContent = "Play";
        return;
      }
      play.textContent = "Pause";
      timer = setInterval(() => {
        page.frame = (page.frame + 1) % doc.animation.frames;
        redraw();
      }, 1000 / doc.animation.fps);
    });
  }

  const fmt = (x) => String(Math.round(x * 1000) / 1000);

  function updateStatus() {
    const frame = document.getElementById("frame");
    frame.textContent = doc.animation.frames > 1
      ? "frame " + (page.frame + 1) + " of " + doc.animation.frames : "";
    const cam = page.camera;
    const parts = ["cgpy run", doc.scene || doc.sources.map((s) => s.name).join(" ")];
    parts.push("--rotate-y " + fmt(cam.rotate_y), "--rotate-x " + fmt(cam.rotate_x));
    if (cam.eye.some((x, k) => x !== doc.camera.eye[k])) {
      parts.push("--eye " + cam.eye.map(fmt).join(","));
    }
    for (const u of controlled) {
      if (u.control && u.current.some((x, k) => x !== u.start[k])) {
        parts.push("--uniform " + u.cg + "=" + u.current.map(fmt).join(","));
      }
    }
    if (doc.effect && doc.effect.technique) parts.push("--technique " + doc.effect.technique);
    document.getElementById("command").textContent = parts.join(" ");
    // what WebGL2 cannot draw as cgpy run does (polygon modes), under the command
    if (doc.notes && doc.notes.length && !document.getElementById("notes")) {
      const list = document.createElement("p");
      list.id = "notes";
      list.className = "command";
      list.textContent = doc.notes.join(" · ");
      document.getElementById("command").parentElement.after(list);
    }
  }

  // ------------------------------------------------------------------ controls

  const AXES = ["x", "y", "z", "w"];
  const hex = (v) => "#" + v.slice(0, 3).map((x) =>
    Math.round(Math.min(1, Math.max(0, x)) * 255).toString(16).padStart(2, "0")).join("");

  const resetters = [];

  function slider(u, k, control, parent) {
    const row = document.createElement("div");
    row.className = "row";
    const axis = document.createElement("span");
    axis.className = "axis";
    axis.textContent = u.current.length > 1 ? AXES[k] : "";
    const range = document.createElement("input");
    range.type = "range";
    range.min = control.min;
    range.max = control.max;
    range.step = control.step;
    range.value = u.current[k];
    range.setAttribute("aria-label", u.cg + (u.current.length > 1 ? "." + AXES[k] : ""));
    range.dataset.uniform = u.cg;
    range.dataset.component = k;
    const number = document.createElement("input");
    number.type = "number";
    number.step = control.step;
    number.value = u.current[k];
    const set = (value, from) => {
      if (!Number.isFinite(value)) return;
      u.current[k] = value;
      if (from !== range) range.value = value;
      if (from !== number) number.value = fmt(value);
      redraw();
    };
    range.addEventListener("input", () => set(Number(range.value), range));
    number.addEventListener("change", () => set(Number(number.value), number));
    resetters.push(() => { range.value = u.start[k]; number.value = u.start[k]; });
    row.append(axis, range, number);
    parent.append(row);
  }

  function buildControls() {
    const box = document.getElementById("controls");
    let shown = 0;
    for (const u of controlled) {
      if (u.state) continue;
      const name = document.createElement("div");
      name.className = "name";
      name.textContent = u.cg;
      const note = document.createElement("small");
      const label = u.control && u.control.label !== u.cg ? u.control.label + " · " : "";
      note.textContent = label + u.type + (u.normalize ? ", normalised" : "") +
        (u.orbit ? ", orbits" : "");
      name.append(note);
      const cell = document.createElement("div");
      const c = u.control;
      if (!c) {
        cell.className = "fixed";
        cell.textContent = u.value.length <= 16
          ? "fixed: " + u.value.map(fmt).join(", ") : "fixed (" + u.value.length + " values)";
      } else if (c.type === "checkbox") {
        const box_ = document.createElement("input");
        box_.type = "checkbox";
        box_.checked = u.current[0] !== 0;
        box_.dataset.uniform = u.cg;
        box_.addEventListener("change", () => { u.current[0] = box_.checked ? 1 : 0; redraw(); });
        resetters.push(() => { box_.checked = u.start[0] !== 0; });
        cell.append(box_);
      } else if (c.type === "colour") {
        const row = document.createElement("div");
        row.className = "row";
        const pick = document.createElement("input");
        pick.type = "color";
        pick.value = hex(u.current);
        pick.dataset.uniform = u.cg;
        pick.addEventListener("input", () => {
          for (let k = 0; k < 3; k++) u.current[k] = parseInt(pick.value.substr(1 + 2 * k, 2), 16) / 255;
          redraw();
        });
        resetters.push(() => { pick.value = hex(u.start); });
        row.append(pick);
        cell.append(row);
        if (c.alpha) slider(u, 3, { min: 0, max: 1, step: 0.001 }, cell);
      } else {
        for (let k = 0; k < u.current.length; k++) slider(u, k, c, cell);
      }
      box.append(name, cell);
      shown += 1;
    }
    if (!shown) {
      const empty = document.createElement("div");
      empty.className = "empty";
      empty.textContent = "The programs have no uniforms to change (the state matrices follow the camera).";
      box.append(empty);
    }
    for (const smp of allSamplers) {
      const name = document.createElement("div");
      name.className = "name";
      name.textContent = smp.cg;
      const note = document.createElement("small");
      note.textContent = "sampler";
      name.append(note);
      const cell = document.createElement("div");
      cell.className = "fixed texture";
      if (smp.texture === null) {
        cell.textContent = "no texture: reads (0, 0, 0, 1), as cgpy run";
      } else {
        const t = doc.textures[smp.texture];
        const img = document.createElement("img");
        img.src = "data:image/png;base64," + t.png;
        img.alt = t.name;
        cell.append(img, document.createTextNode(
          t.name + " · " + t.width + "×" + t.height + " · " + t.filter));
      }
      box.append(name, cell);
    }
    // each state uniform once (an effect's passes read the same SAS parameter)
    const states = controlled.filter((u, k) => u.state &&
      controlled.findIndex((v) => v.state && v.cg === u.cg) === k);
    if (states.length) {
      const name = document.createElement("div");
      name.className = "name";
      name.textContent = "camera";
      const cell = document.createElement("div");
      const note = document.createElement("small");
      note.textContent = "follows the view";
      name.append(note);
      cell.className = "fixed";
      for (const u of states) {
        const line = document.createElement("div");
        const xform = u.state.xform === "IDENTITY" ? "" : ":" + u.state.xform;
        line.textContent = u.cg + " = " + u.state.matrix + xform;
        cell.append(line);
      }
      box.append(name, cell);
    }
    document.getElementById("reset-values").addEventListener("click", () => {
      // in place: an effect's passes share one array per parameter
      for (const u of controlled) (u.start || u.value).forEach((x, k) => { u.current[k] = x; });
      for (const r of resetters) r();
      redraw();
    });
  }

  // ------------------------------------------------------------------ sources

  function buildSources() {
    const tabs = document.getElementById("tabs");
    const pre = document.getElementById("source");
    const items = doc.sources.map((s) => ({ label: s.name || s.stage, text: s.text }));
    const named = doc.passes.length > 1; // an effect's passes: say which
    for (const p of doc.passes) {
      const prefix = named ? p.name + ": " : "";
      items.push({ label: prefix + "vertex · GLSL ES", text: p.vertex });
      items.push({ label: prefix + "fragment · GLSL ES", text: p.fragment });
    }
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
    // the fragment program: where the lab's work is; an effect's one file
    show(doc.effect ? 0 : items.length > 1 ? 1 : 0);
  }

  // ------------------------------------------------------------------ start

  buildControls();
  buildSources();
  updateStatus();

  if (!gl) {
    fail(
      "This page needs WebGL2, and this browser does not offer it.",
      "The Cg programs are translated to GLSL ES 3.00, which only WebGL2 runs. Try a current " +
      "Firefox, Chrome, Edge or Safari, and check that hardware acceleration (or WebGL) is not " +
      "turned off. The sources and uniforms are still shown here, and \"cgpy run\" draws the " +
      "same scene on the command line.",
    );
    page.ready = Promise.resolve(false);
  } else {
    const info = gl.getExtension("WEBGL_debug_renderer_info");
    document.getElementById("renderer").textContent = "WebGL2 on " +
      (info ? gl.getParameter(info.UNMASKED_RENDERER_WEBGL) : gl.getParameter(gl.RENDERER)) +
      " · mesh " + doc.mesh.name + ", " + doc.mesh.vertices + " vertices, " +
      doc.mesh.count / 3 + " triangles";
    page.ready = (async () => {
      try {
        black = gl.createTexture();
        gl.bindTexture(gl.TEXTURE_2D, black);
        gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA8, 1, 1, 0, gl.RGBA, gl.UNSIGNED_BYTE,
                      new Uint8Array([0, 0, 0, 255]));
        textures = await Promise.all(doc.textures.map(loadTexture));
        built = doc.passes.map(buildPass);
        draw();
        return true;
      } catch (e) {
        fail("The scene cannot be drawn.", String(e.message || e));
        return false;
      }
    })();
  }
})();
