// The report's interactive 3-D replay (report.py inlines it after three.js and its
// OrbitControls). It reads the JSON of render/replay_scene.h from #replay-data and drives:
//   - the clock: play, pause, speed, the time slider, one stored sample back or on, the URL
//     fragment (#t=SECONDS&camera=top|chase|orbit&robot=NAME) and #replay-time;
//   - the figures' time cursors (figures with data-time-axis) and click-to-seek;
//   - the 3-D view, when the browser has WebGL: robots as their models' meshes (instanced, one
//     draw call per model and backend, so a thousand robots stay a few), trails, slot targets,
//     formation links, the leader's desired path, obstacles, and the three cameras.
// The clock works without WebGL, so the rest of the page does too.
// window.formationReplay lets a test (or a curious reader's console) ask what is drawn.
(function () {
  'use strict';
  var root = document.getElementById('replay');
  var source = document.getElementById('replay-data');
  if (!root || !source) return;
  var data = JSON.parse(source.textContent);

  function bytes(base64) {
    var text = atob(base64);
    var out = new Uint8Array(text.length);
    for (var i = 0; i < text.length; ++i) out[i] = text.charCodeAt(i);
    return out.buffer;
  }
  function floats(base64) { return new Float32Array(bytes(base64)); }
  function indices(base64) { return new Uint32Array(bytes(base64)); }

  var robotCount = data.robots.length;
  var runs = data.runs.map(function (run, r) {
    return {name: run.name, label: run.label, opacity: run.opacity, lightness: run.lightness,
            solid: r === 0, t: floats(run.t), pose: floats(run.pose),
            ref: run.ref ? floats(run.ref) : null, visible: true, loggedSamples: run.logged_samples};
  });
  var main = runs[0];
  var end = 0;
  runs.forEach(function (run) { if (run.t.length) end = Math.max(end, run.t[run.t.length - 1]); });

  // ---- where each run is at a time ---------------------------------------------------------
  // The stored sample at or before `time` and the fraction of the way to the next one.
  function locate(run, time) {
    var t = run.t, n = t.length;
    if (n === 0) return null;
    if (time <= t[0]) return {k: 0, f: 0};
    if (time >= t[n - 1]) return {k: n - 1, f: 0};
    var low = 0, high = n - 1;
    while (high - low > 1) {
      var middle = (low + high) >> 1;
      if (t[middle] <= time) low = middle; else high = middle;
    }
    return {k: low, f: (time - t[low]) / (t[high] - t[low])};
  }
  function wrap(angle) { return Math.atan2(Math.sin(angle), Math.cos(angle)); }
  // Robot i's pose, interpolated between stored samples (the heading the short way round).
  function poseAt(run, at, i) {
    var p = run.pose, a = (at.k * robotCount + i) * 3;
    if (at.f === 0) return {x: p[a], y: p[a + 1], theta: p[a + 2]};
    var b = a + robotCount * 3, f = at.f;
    return {x: p[a] + f * (p[b] - p[a]), y: p[a + 1] + f * (p[b + 1] - p[a + 1]),
            theta: p[a + 2] + f * wrap(p[b + 2] - p[a + 2])};
  }
  function refAt(run, at, i) {
    var p = run.ref, a = (at.k * robotCount + i) * 2;
    if (at.f === 0) return {x: p[a], y: p[a + 1]};
    var b = a + robotCount * 2, f = at.f;
    return {x: p[a] + f * (p[b] - p[a]), y: p[a + 1] + f * (p[b + 1] - p[a + 1])};
  }

  // ---- the clock and its controls ----------------------------------------------------------
  var $ = function (id) { return document.getElementById(id); };
  var slider = $('replay-slider'), timeText = $('replay-time'), playButton = $('replay-play');
  var speedSelect = $('replay-speed'), cameraSelect = $('replay-camera');
  var robotSelect = $('replay-robot'), link = $('replay-link');
  var state = {time: 0, playing: false, speed: 1, camera: 'top', robot: 0};
  var view = null;  // the 3-D view, when there is WebGL
  var listeners = [];

  slider.max = String(end);
  data.robots.forEach(function (robot, i) {
    var option = document.createElement('option');
    option.value = String(i);
    option.textContent = robot.name;
    robotSelect.appendChild(option);
  });

  function fragment() {
    var text = '#t=' + state.time.toFixed(2) + '&camera=' + state.camera;
    if (state.camera === 'chase') text += '&robot=' + encodeURIComponent(data.robots[state.robot].name);
    return text;
  }
  function seek(time) {
    state.time = Math.min(end, Math.max(0, isFinite(time) ? time : 0));
    slider.value = String(state.time);
    timeText.textContent = state.time.toFixed(2);
    link.href = fragment();
    listeners.forEach(function (listener) { listener(state.time); });
    if (view) view.invalidate();
  }
  function setPlaying(playing) {
    state.playing = playing && end > 0;
    if (state.playing && state.time >= end) seek(0);
    playButton.textContent = state.playing ? '❚❚ pause' : '▶ play';
    playButton.setAttribute('aria-pressed', state.playing ? 'true' : 'false');
  }
  // One stored sample of the solid run back (−1) or on (+1).
  function step(direction) {
    setPlaying(false);
    var at = locate(main, state.time);
    if (!at) return;
    var k = at.k;
    if (direction > 0) k = Math.min(main.t.length - 1, k + 1);
    else if (at.f === 0) k = Math.max(0, k - 1);
    seek(main.t[k]);
  }
  function setSpeed(speed) {
    state.speed = speed;
    speedSelect.value = String(speed);
  }
  function setCamera(camera, robot) {
    if (['top', 'chase', 'orbit'].indexOf(camera) < 0) camera = 'top';
    state.camera = camera;
    if (robot !== undefined && robot >= 0 && robot < robotCount) state.robot = robot;
    cameraSelect.value = camera;
    robotSelect.value = String(state.robot);
    robotSelect.disabled = camera !== 'chase';
    link.href = fragment();
    if (view) view.cameraChanged();
  }
  function robotNamed(name) {
    for (var i = 0; i < robotCount; ++i) if (data.robots[i].name === name) return i;
    return -1;
  }
  // #t=SECONDS&camera=top|chase|orbit&robot=NAME: paused at that moment, with that camera.
  function readFragment() {
    var fields = {};
    location.hash.replace(/^#/, '').split('&').forEach(function (pair) {
      var at = pair.indexOf('=');
      if (at > 0) fields[pair.slice(0, at)] = decodeURIComponent(pair.slice(at + 1));
    });
    // The moment first: the orbit camera starts from where the formation is then.
    if (fields.t !== undefined) {
      setPlaying(false);
      seek(parseFloat(fields.t));
    }
    if (fields.camera !== undefined || fields.robot !== undefined) {
      setCamera(fields.camera || state.camera,
                fields.robot !== undefined ? robotNamed(fields.robot) : undefined);
    }
  }

  playButton.addEventListener('click', function () { setPlaying(!state.playing); });
  $('replay-back').addEventListener('click', function () { step(-1); });
  $('replay-forward').addEventListener('click', function () { step(1); });
  slider.addEventListener('input', function () { seek(parseFloat(slider.value)); });
  speedSelect.addEventListener('change', function () { setSpeed(parseFloat(speedSelect.value)); });
  cameraSelect.addEventListener('change', function () { setCamera(cameraSelect.value); });
  robotSelect.addEventListener('change', function () {
    setCamera('chase', parseInt(robotSelect.value, 10));
  });
  window.addEventListener('hashchange', readFragment);
  var speeds = [0.25, 0.5, 1, 2, 4, 8];
  document.addEventListener('keydown', function (event) {
    var target = event.target;
    if (target && (target.tagName === 'SELECT' || target.tagName === 'TEXTAREA' ||
                   (target.tagName === 'INPUT' && target.type !== 'range'))) return;
    if (event.altKey || event.ctrlKey || event.metaKey) return;
    var speed = speeds.indexOf(state.speed);
    switch (event.key) {
      case ' ': setPlaying(!state.playing); break;
      case 'ArrowLeft': step(-1); break;
      case 'ArrowRight': step(1); break;
      case 'ArrowUp': setSpeed(speeds[Math.min(speeds.length - 1, speed + 1)]); break;
      case 'ArrowDown': setSpeed(speeds[Math.max(0, speed - 1)]); break;
      case '1': setCamera('top'); break;
      case '2': setCamera('chase'); break;
      case '3': setCamera('orbit'); break;
      default: return;
    }
    event.preventDefault();
  });

  // ---- the figures' time cursors -----------------------------------------------------------
  document.querySelectorAll('[data-time-axis]').forEach(function (box) {
    var axis = JSON.parse(box.dataset.timeAxis);
    var cursor = document.createElement('div');
    cursor.className = 'time-cursor';
    cursor.style.top = (100 * axis.top) + '%';
    cursor.style.height = (100 * (axis.bottom - axis.top)) + '%';
    box.appendChild(cursor);
    listeners.push(function (time) {
      var x = axis.left + (time - axis.t0) / (axis.t1 - axis.t0) * (axis.right - axis.left);
      cursor.style.left = (100 * x) + '%';
      cursor.hidden = x < axis.left || x > axis.right;
    });
    box.addEventListener('click', function (event) {
      var rect = box.getBoundingClientRect();
      var x = (event.clientX - rect.left) / rect.width;
      if (x < axis.left || x > axis.right) return;
      setPlaying(false);
      seek(axis.t0 + (x - axis.left) / (axis.right - axis.left) * (axis.t1 - axis.t0));
      root.scrollIntoView({block: 'nearest'});
    });
  });

  // ---- the 3-D view ------------------------------------------------------------------------
  var fallback = $('replay-fallback');
  function webglAvailable() {
    try {
      var canvas = document.createElement('canvas');
      return !!(window.WebGLRenderingContext &&
                (canvas.getContext('webgl2') || canvas.getContext('webgl')));
    } catch (error) {
      return false;
    }
  }
  if (typeof THREE === 'undefined') {
    fallback.textContent = 'No 3-D replay: three.js was not installed when this page was ' +
        'written (apt-get install libjs-three, then `formation report` again). The time ' +
        'slider, the figures\u2019 cursors and everything below still work.';
    fallback.hidden = false;
  } else if (!webglAvailable()) {
    fallback.textContent = 'No 3-D replay here: this browser gives the page no WebGL. The ' +
        'time slider, the figures\u2019 cursors and everything below still work; another ' +
        'browser, or this one with hardware acceleration on, shows the replay.';
    fallback.hidden = false;
  } else {
    view = makeView();
  }

  function makeView() {
    var canvas = $('replay-canvas');
    canvas.hidden = false;
    // Multisampling costs a software renderer (Chromium's SwiftShader, where there is no GPU)
    // most of its time with many robots: a few robots are drawn smooth, a crowd fast.
    var drawnRobots = robotCount * runs.length;
    var renderer = new THREE.WebGLRenderer({canvas: canvas, antialias: drawnRobots <= 64});
    renderer.setPixelRatio(Math.min(2, window.devicePixelRatio || 1));
    renderer.setClearColor(0xf2f2ee);
    var scene = new THREE.Scene();
    // The grid fades into the distance, where its lines would crowd into a moiré.
    scene.fog = new THREE.Fog(0xf2f2ee, 1e4, 2e4);
    var camera = new THREE.PerspectiveCamera(45, 16 / 9, 0.05, 5000);  // near: a chase close up
    camera.up.set(0, 0, 1);
    scene.add(new THREE.HemisphereLight(0xffffff, 0x808080, 0.75));
    var sun = new THREE.DirectionalLight(0xffffff, 0.55);
    sun.position.set(-0.35, -0.5, 1);
    scene.add(sun);

    // The floor: a grid over everything the robots and the path reach, 1 m apart.
    var low = [Infinity, Infinity], high = [-Infinity, -Infinity];
    function extend(x, y) {
      if (!isFinite(x) || !isFinite(y)) return;
      low[0] = Math.min(low[0], x); low[1] = Math.min(low[1], y);
      high[0] = Math.max(high[0], x); high[1] = Math.max(high[1], y);
    }
    runs.forEach(function (run) {
      for (var a = 0; a < run.pose.length; a += 3) extend(run.pose[a], run.pose[a + 1]);
    });
    var path = floats(data.path);
    for (var a = 0; a + 1 < path.length; a += 2) extend(path[a], path[a + 1]);
    data.obstacles.forEach(function (o) { extend(o.x, o.y); });
    if (!isFinite(low[0])) { low = [-5, -5]; high = [5, 5]; }
    // Reaching 10 m beyond, as the orbit and chase cameras look towards the horizon (whole
    // tens of metres, so the pieces below tile it).
    var span = 10 * Math.ceil((Math.max(high[0] - low[0], high[1] - low[1]) + 20) / 10);
    var gridX = Math.round((low[0] + high[0]) / 2), gridY = Math.round((low[1] + high[1]) / 2);
    if (span > 400) {
      // A run that flew far (one that went unstable reaches kilometres): 400 m of grid around
      // where the formation started, not a grid of millions of lines.
      span = 400;
      var startX = 0, startY = 0, counted = 0;
      for (var i0 = 0; i0 < robotCount; ++i0) {
        if (isFinite(main.pose[3 * i0]) && isFinite(main.pose[3 * i0 + 1])) {
          startX += main.pose[3 * i0]; startY += main.pose[3 * i0 + 1]; ++counted;
        }
      }
      gridX = counted ? Math.round(startX / counted) : 0;
      gridY = counted ? Math.round(startY / counted) : 0;
    }
    // The grid: lines 1 m apart, each cut into 5 m pieces, as a line running behind the
    // camera is dropped whole by some software renderers (Chromium's SwiftShader). Lines, not a
    // texture: a texture on the whole floor costs a software renderer a third of its frame.
    var gridPoints = [], half = span / 2;
    for (var line = -half; line <= half; ++line) {
      for (var piece = -half; piece < half; piece += 5) {
        gridPoints.push(gridX + line, gridY + piece, 0, gridX + line, gridY + piece + 5, 0,
                        gridX + piece, gridY + line, 0, gridX + piece + 5, gridY + line, 0);
      }
    }
    var gridGeometry = new THREE.BufferGeometry();
    gridGeometry.setAttribute('position', new THREE.BufferAttribute(new Float32Array(gridPoints), 3));
    var grid = new THREE.LineSegments(gridGeometry, new THREE.LineBasicMaterial({color: 0xd2d2c8}));
    grid.renderOrder = -1;
    scene.add(grid);
    var axes = new THREE.AxesHelper(1);
    axes.position.z = 0.003;
    scene.add(axes);

    // The leader's desired path.
    if (path.length >= 4) {
      var pathGeometry = new THREE.BufferGeometry();
      var pathPoints = new Float32Array(path.length / 2 * 3);
      for (var p = 0; p < path.length / 2; ++p) {
        pathPoints[3 * p] = path[2 * p];
        pathPoints[3 * p + 1] = path[2 * p + 1];
        pathPoints[3 * p + 2] = 0.002;
      }
      pathGeometry.setAttribute('position', new THREE.BufferAttribute(pathPoints, 3));
      scene.add(new THREE.Line(pathGeometry,
                               new THREE.LineBasicMaterial({color: 0x888888, transparent: true,
                                                            opacity: 0.7})));
    }

    // Obstacles stand on the floor.
    data.obstacles.forEach(function (o) {
      var geometry = o.shape === 'box' ? new THREE.BoxBufferGeometry(o.size_x, o.size_y, o.height)
          : new THREE.CylinderBufferGeometry(o.size_x / 2, o.size_x / 2, o.height, 32);
      var mesh = new THREE.Mesh(geometry, new THREE.MeshLambertMaterial({color: 0x9e9485}));
      if (o.shape !== 'box') mesh.rotation.x = Math.PI / 2;  // three's cylinders stand on y
      var holder = new THREE.Group();
      holder.add(mesh);
      holder.position.set(o.x, o.y, o.height / 2);
      holder.rotation.z = o.yaw || 0;
      scene.add(holder);
    });

    // Each model's chassis and wheel, flat-shaded as the frames draw them.
    var crowd = drawnRobots > 64;
    var models = data.models.map(function (model) {
      // How high the robot stands: its name is written just above.
      var chassisPoints = floats(model.chassis.positions), top = 0;
      for (var z = 2; z < chassisPoints.length; z += 3) top = Math.max(top, chassisPoints[z]);
      top += model.wheel_radius;
      function geometry(mesh) {
        var g = new THREE.BufferGeometry();
        g.setAttribute('position', new THREE.BufferAttribute(floats(mesh.positions), 3));
        g.setIndex(new THREE.BufferAttribute(indices(mesh.indices), 1));
        var flat = g.toNonIndexed();
        flat.computeVertexNormals();
        return flat;
      }
      if (!crowd) {
        return {name: model.name, radius: model.wheel_radius, track: model.track, top: top,
                ring: model.ring_scale, chassis: geometry(model.chassis),
                wheel: geometry(model.wheel)};
      }
      // A crowd: the chassis decimated (replay_scene.h), the wheel a 6-sided cylinder of the
      // wheel mesh's size (three's cylinders lie along y, as the wheel's axle).
      var wheel = floats(model.wheel.positions), width = 0;
      for (var v = 1; v < wheel.length; v += 3) width = Math.max(width, Math.abs(wheel[v]));
      return {name: model.name, radius: model.wheel_radius, track: model.track, top: top,
              ring: model.ring_scale, chassis: geometry(model.crowd_chassis),
              wheel: new THREE.CylinderBufferGeometry(model.wheel_radius, model.wheel_radius,
                                                      2 * width, 6).toNonIndexed()};
    });

    function shade(rgb, lightness) {
      var towards = lightness > 0 ? 1 : 0, share = Math.min(Math.abs(lightness), 1);
      return new THREE.Color(rgb[0] + share * (towards - rgb[0]), rgb[1] + share * (towards - rgb[1]),
                             rgb[2] + share * (towards - rgb[2]));
    }
    function material(color, opacity) {
      return new THREE.MeshLambertMaterial({color: color, transparent: opacity < 1,
                                            opacity: opacity, depthWrite: opacity >= 1});
    }
    // Colours per instance, multiplied into the material's (white): one draw call for all the
    // robots of a model in a run, however many colours they have.
    function coloured(material) {
      material.onBeforeCompile = function (shader) {
        shader.vertexShader = 'attribute vec3 instanceColor;\nvarying vec3 vInstanceColor;\n' +
            shader.vertexShader.replace('void main() {',
                                        'void main() {\n\tvInstanceColor = instanceColor;');
        shader.fragmentShader = 'varying vec3 vInstanceColor;\n' + shader.fragmentShader.replace(
            'vec4 diffuseColor = vec4( diffuse, opacity );',
            'vec4 diffuseColor = vec4( diffuse * vInstanceColor, opacity );');
      };
      return material;
    }
    // One instanced mesh of a geometry for the given robots (slot[i]: robot i's instance),
    // each in colourOf(i).
    function Instances(group, geometry, colorOf, opacity, robots) {
      var mine = geometry.clone();  // three r111 uploads one instance buffer per geometry
      var colors = new Float32Array(robots.length * 3);
      this.slot = [];
      for (var n = 0; n < robots.length; ++n) {
        var color = colorOf(robots[n]);
        colors[3 * n] = color.r; colors[3 * n + 1] = color.g; colors[3 * n + 2] = color.b;
        this.slot[robots[n]] = n;
      }
      mine.setAttribute('instanceColor', new THREE.InstancedBufferAttribute(colors, 3));
      this.mesh = new THREE.InstancedMesh(mine, coloured(material(0xffffff, opacity)),
                                          robots.length);
      this.mesh.frustumCulled = false;
      this.mesh.instanceMatrix.setUsage(THREE.DynamicDrawUsage);
      this.colors = colors;
      group.add(this.mesh);
    }
    Instances.prototype.set = function (i, matrix) {
      this.mesh.setMatrixAt(this.slot[i], matrix);
    };
    Instances.prototype.colorOf = function (i) {
      var n = this.slot[i];
      return new THREE.Color(this.colors[3 * n], this.colors[3 * n + 1], this.colors[3 * n + 2]);
    };
    Instances.prototype.done = function () {
      this.mesh.instanceMatrix.needsUpdate = true;
    };

    // Trail segments stored over all runs (every logged sample of a few robots' minute, a
    // hundred robots' every fifth of a second), and drawn at once: where more are stored, the
    // trails show the last seconds only, as many as the drawn budget allows (5 s at least).
    var trailBudget = 60000, drawnTrailBudget = 8000;
    var trailMaterialShader = {
      vertexShader: 'attribute float aTime; attribute vec3 aColor; varying float vTime; ' +
          'varying vec3 vColor; void main() { vTime = aTime; vColor = aColor; ' +
          'gl_Position = projectionMatrix * modelViewMatrix * vec4(position, 1.0); }',
      fragmentShader: 'uniform float uTime; uniform float uOpacity; varying float vTime; ' +
          'varying vec3 vColor; void main() { ' +
          'float recent = vTime > uTime - 10.0 ? 0.75 : 0.3; ' +
          'gl_FragColor = vec4(vColor, recent * uOpacity); }'
    };

    // Per run: its robots (instanced per model), wheels, trails; the solid run also
    // its slot targets, formation links and the leader's ring.
    var unit = new THREE.Matrix4(), offset = new THREE.Matrix4(), spin = new THREE.Matrix4();
    var segmentsPerRun = Math.floor(trailBudget / runs.length);
    var storedSegments = 0;
    runs.forEach(function (run) {
      run.group = new THREE.Group();
      scene.add(run.group);
      var opacity = run.solid ? 1 : run.opacity;
      run.chassis = [];
      run.wheels = [];
      models.forEach(function (model, m) {
        var mine = [];
        data.robots.forEach(function (robot, i) { if (robot.model === m) mine.push(i); });
        if (!mine.length) { run.chassis.push(null); run.wheels.push(null); return; }
        run.chassis.push(new Instances(run.group, model.chassis, function (i) {
          return shade(data.robots[i].color, run.lightness);
        }, opacity, mine));
        var wheelRobots = [];
        mine.forEach(function (i) { wheelRobots.push(2 * i, 2 * i + 1); });
        run.wheels.push(new Instances(run.group, model.wheel, function () {
          return new THREE.Color(0.12, 0.12, 0.12);
        }, opacity, wheelRobots));
      });
      // The wheels' rolled angles, from how far each side travelled between stored samples.
      var n = run.t.length;
      run.roll = new Float32Array(n * robotCount * 2);
      for (var i = 0; i < robotCount; ++i) {
        var model = models[data.robots[i].model];
        var left = 0, right = 0;
        for (var k = 1; k < n; ++k) {
          var a = ((k - 1) * robotCount + i) * 3, b = (k * robotCount + i) * 3, pose = run.pose;
          var forward = (pose[b] - pose[a]) * Math.cos(pose[a + 2]) +
                        (pose[b + 1] - pose[a + 1]) * Math.sin(pose[a + 2]);
          var turn = wrap(pose[b + 2] - pose[a + 2]) * model.track / 2;
          left += (forward - turn) / model.radius;
          right += (forward + turn) / model.radius;
          run.roll[(k * robotCount + i) * 2] = left;
          run.roll[(k * robotCount + i) * 2 + 1] = right;
        }
      }
      // Trails: one line-segment buffer per run, ordered by time, so that the segments up to
      // a moment are a prefix of it (its draw range). Thinned to the budget: what a screen of
      // robots can show, not every logged sample.
      var every = Math.max(1, Math.ceil((n - 1) * robotCount / segmentsPerRun));
      run.trailEvery = every;
      var laterEnds = [];
      for (var k2 = every; k2 < n; k2 += every) laterEnds.push(k2);
      var count = laterEnds.length * robotCount;
      var positions = new Float32Array(count * 6), times = new Float32Array(count * 2),
          colors = new Float32Array(count * 6);
      run.trailTimes = new Float32Array(laterEnds.length);
      var robotColors = data.robots.map(function (robot) { return shade(robot.color, run.lightness); });
      for (var e = 0; e < laterEnds.length; ++e) {
        var later = laterEnds[e];
        run.trailTimes[e] = run.t[later];
        for (var robotIndex = 0; robotIndex < robotCount; ++robotIndex) {
          var s = e * robotCount + robotIndex;
          var from = ((later - every) * robotCount + robotIndex) * 3,
              to = (later * robotCount + robotIndex) * 3;
          positions[6 * s] = run.pose[from]; positions[6 * s + 1] = run.pose[from + 1];
          positions[6 * s + 2] = 0.003;
          positions[6 * s + 3] = run.pose[to]; positions[6 * s + 4] = run.pose[to + 1];
          positions[6 * s + 5] = 0.003;
          times[2 * s] = times[2 * s + 1] = run.t[later];
          var color = robotColors[robotIndex];
          colors[6 * s] = colors[6 * s + 3] = color.r;
          colors[6 * s + 1] = colors[6 * s + 4] = color.g;
          colors[6 * s + 2] = colors[6 * s + 5] = color.b;
        }
      }
      var trailGeometry = new THREE.BufferGeometry();
      trailGeometry.setAttribute('position', new THREE.BufferAttribute(positions, 3));
      trailGeometry.setAttribute('aTime', new THREE.BufferAttribute(times, 1));
      trailGeometry.setAttribute('aColor', new THREE.BufferAttribute(colors, 3));
      run.trailGeometry = trailGeometry;
      storedSegments += count;
      run.trailUniforms = {uTime: {value: 0}, uOpacity: {value: run.solid ? 1 : run.opacity}};
      var trails = new THREE.LineSegments(trailGeometry, new THREE.ShaderMaterial({
        uniforms: run.trailUniforms, vertexShader: trailMaterialShader.vertexShader,
        fragmentShader: trailMaterialShader.fragmentShader, transparent: true, depthWrite: false}));
      trails.frustumCulled = false;
      run.group.add(trails);
    });

    var trailSeconds = storedSegments <= drawnTrailBudget ? Infinity
        : Math.max(5, end * drawnTrailBudget / storedSegments);

    // The solid run's slot targets (rings), formation links and the leader's gold ring.
    var followers = [];
    data.robots.forEach(function (robot, i) { if (robot.follows >= 0) followers.push(i); });
    var rings = [];
    models.forEach(function (model, m) {
      var mine = followers.filter(function (i) { return data.robots[i].model === m; });
      rings.push(mine.length ? new Instances(main.group, new THREE.RingBufferGeometry(
          0.14 * model.ring, 0.2 * model.ring, crowd ? 12 : 24), function (i) {
        return shade(data.robots[i].color, 0);
      }, 0.8, mine) : null);
    });
    var linkPositions = new Float32Array(Math.max(1, followers.length) * 6);
    var linkGeometry = new THREE.BufferGeometry();
    linkGeometry.setAttribute('position', new THREE.BufferAttribute(linkPositions, 3));
    var links = new THREE.LineSegments(linkGeometry, new THREE.LineBasicMaterial(
        {color: 0x404040, transparent: true, opacity: 0.7}));
    links.frustumCulled = false;
    main.group.add(links);
    var leaderRing = new THREE.Mesh(new THREE.RingBufferGeometry(0.36, 0.44, 32),
                                    new THREE.MeshBasicMaterial({color: 0xf2bf1a, transparent: true,
                                                                 opacity: 0.9}));
    leaderRing.position.z = 0.004;
    main.group.add(leaderRing);

    // Names beside the solid run's robots, for a formation small enough to read them.
    var labels = [];
    var overlay = $('replay-labels');
    if (robotCount <= 16) {
      data.robots.forEach(function (robot) {
        var label = document.createElement('span');
        label.textContent = robot.name;
        overlay.appendChild(label);
        labels.push(label);
      });
    }

    // The legend: one switch per run.
    var legend = $('replay-legend');
    runs.forEach(function (run, r) {
      var item = document.createElement('label');
      var box = document.createElement('input');
      box.type = 'checkbox';
      box.checked = true;
      box.dataset.run = run.name;
      box.addEventListener('change', function () { setVisible(r, box.checked); });
      item.appendChild(box);
      var swatch = document.createElement('span');
      swatch.className = 'swatch';
      swatch.style.opacity = run.solid ? 1 : Math.max(0.3, run.opacity);
      swatch.style.background = '#' + shade([0.15, 0.45, 0.85], run.lightness).getHexString();
      item.appendChild(swatch);
      item.appendChild(document.createTextNode(run.solid ? run.label + ' (solid)' : run.label));
      legend.appendChild(item);
      run.checkbox = box;
    });
    function setVisible(r, visible) {
      runs[r].visible = visible;
      runs[r].group.visible = visible;
      runs[r].checkbox.checked = visible;
      invalidate();
    }

    // How many of the ascending `times` are at or before `time`.
    function countUpTo(times, time) {
      var low = 0, high = times.length;
      while (low < high) {
        var middle = (low + high) >> 1;
        if (times[middle] <= time) low = middle + 1; else high = middle;
      }
      return low;
    }
    var body = new THREE.Matrix4();
    function place(time) {
      runs.forEach(function (run) {
        run.trailUniforms.uTime.value = time;
        // The segments that ended by now: a prefix, as they are ordered by time.
        var first = countUpTo(run.trailTimes, time - trailSeconds);
        var ended = countUpTo(run.trailTimes, time);
        run.trailGeometry.setDrawRange(first * robotCount * 2, (ended - first) * robotCount * 2);
        var at = locate(run, time);
        if (!at) { run.group.visible = false; return; }
        for (var i = 0; i < robotCount; ++i) {
          var m = data.robots[i].model, model = models[m];
          var pose = poseAt(run, at, i);
          body.makeRotationZ(pose.theta).setPosition(pose.x, pose.y, model.radius);
          run.chassis[m].set(i, body);
          var rolled = (at.k * robotCount + i) * 2;
          for (var side = 0; side < 2; ++side) {
            offset.makeTranslation(0, (side === 0 ? 0.5 : -0.5) * model.track, 0);
            spin.makeRotationY(run.roll[rolled + side]);
            unit.multiplyMatrices(body, offset).multiply(spin);
            run.wheels[m].set(2 * i + side, unit);
          }
        }
        run.chassis.concat(run.wheels).forEach(function (each) { if (each) each.done(); });
      });
      var at = locate(main, time);
      if (!at) return;
      followers.forEach(function (i, f) {
        var target = refAt(main, at, i), m = data.robots[i].model;
        body.makeTranslation(target.x, target.y, 0.004);
        rings[m].set(i, body);
        var me = poseAt(main, at, i), followed = poseAt(main, at, data.robots[i].follows);
        linkPositions.set([me.x, me.y, 0.25, followed.x, followed.y, 0.25], 6 * f);
      });
      rings.forEach(function (each) { if (each) each.done(); });
      linkGeometry.attributes.position.needsUpdate = true;
      var leader = poseAt(main, at, 0);
      leaderRing.position.x = leader.x;
      leaderRing.position.y = leader.y;
    }

    // The cameras. Top and chase are worked out from the moment alone (not smoothed over the
    // frames before), so a #t= link shows the same picture however it was reached.
    var controls = new THREE.OrbitControls(camera, canvas);
    controls.enableKeys = false;  // the arrows step the replay
    controls.enabled = false;
    controls.addEventListener('change', function () { invalidate(); });
    var orbitCentre = null;
    // Where the formation is: the solid run's robots, or (everyRun) those of every run shown,
    // so that the top view keeps a ghost that wandered off in the picture.
    function centre(time, everyRun) {
      var x = 0, y = 0, lowX = Infinity, lowY = Infinity, highX = -Infinity, highY = -Infinity;
      (everyRun ? runs : [main]).forEach(function (run) {
        if (run !== main && !run.visible) return;
        var at = locate(run, time);
        if (!at) return;
        for (var i = 0; i < robotCount; ++i) {
          var pose = poseAt(run, at, i);
          if (run === main) { x += pose.x; y += pose.y; }
          lowX = Math.min(lowX, pose.x); highX = Math.max(highX, pose.x);
          lowY = Math.min(lowY, pose.y); highY = Math.max(highY, pose.y);
        }
      });
      return {x: x / robotCount, y: y / robotCount, width: highX - lowX, height: highY - lowY,
              midX: (lowX + highX) / 2, midY: (lowY + highY) / 2};
    }
    var lookedAt = new THREE.Vector3();
    function fogFor(target) {
      var distance = camera.position.distanceTo(target);
      scene.fog.near = 2.5 * distance;
      scene.fog.far = 7 * distance;
    }
    // Near and far planes for a camera `distance` from what it looks at: 5 km at least, and far
    // enough for a formation spread over kilometres (a run gone unstable).
    function depthFor(distance) {
      var far = Math.max(5000, 4 * distance);
      if (camera.far === far) return;
      camera.far = far;
      camera.near = Math.max(0.05, far / 1e5);
      camera.updateProjectionMatrix();
    }
    function aim(time) {
      var aspect = camera.aspect, tan = Math.tan(camera.fov * Math.PI / 360);
      if (state.camera === 'top') {
        // The formation's extent over the seconds around the moment, so the view breathes slowly.
        var wide = 0, tall = 0, middle = centre(time, true);
        for (var d = -2; d <= 2; d += 0.5) {
          var around = centre(Math.min(end, Math.max(0, time + d)), true);
          wide = Math.max(wide, around.width);
          tall = Math.max(tall, around.height);
        }
        var half = Math.max(3, 0.625 * Math.max(tall, wide / aspect) + 1);
        camera.up.set(0, 1, 0);
        camera.position.set(middle.midX, middle.midY, half / tan);
        depthFor(half / tan);
        camera.lookAt(middle.midX, middle.midY, 0);
        fogFor(lookedAt.set(middle.midX, middle.midY, 0));
      } else if (state.camera === 'chase') {
        // Behind the chosen robot, its heading averaged over the last second (chatter shakes).
        var at = locate(main, time), pose = poseAt(main, at, state.robot);
        var c = 0, s = 0;
        for (var back = 0; back <= 1; back += 0.1) {
          var before = poseAt(main, locate(main, Math.max(0, time - back)), state.robot);
          c += Math.cos(before.theta); s += Math.sin(before.theta);
        }
        var heading = Math.atan2(s, c);
        var size = 3 * models[data.robots[state.robot].model].track + 2;
        depthFor(size);
        camera.up.set(0, 0, 1);
        camera.position.set(pose.x - size * Math.cos(heading), pose.y - size * Math.sin(heading),
                            0.45 * size);
        camera.lookAt(pose.x + 0.5 * Math.cos(heading), pose.y + 0.5 * Math.sin(heading), 0);
        fogFor(lookedAt.set(pose.x, pose.y, 0));
      } else {
        // Orbit: the reader turns and zooms; the view travels with the formation.
        var now = centre(time);
        if (orbitCentre) {
          camera.position.x += now.x - orbitCentre.x;
          camera.position.y += now.y - orbitCentre.y;
        }
        controls.target.set(now.x, now.y, 0);
        orbitCentre = now;
        controls.update();
        depthFor(camera.position.distanceTo(controls.target));
        fogFor(controls.target);
      }
    }
    function cameraChanged() {
      controls.enabled = state.camera === 'orbit';
      if (state.camera === 'orbit') {
        // From the south-west, above, looking at the formation.
        var now = centre(state.time), reach = Math.max(2.5, 1.2 * Math.max(now.width, now.height) + 1.5);
        camera.up.set(0, 0, 1);
        camera.position.set(now.x - 0.6 * reach, now.y - 0.9 * reach, 0.8 * reach);
        orbitCentre = null;
      }
      invalidate();
    }

    var dirty = true, frames = 0;
    function invalidate() { dirty = true; }
    function resize() {
      var width = canvas.parentNode.clientWidth, height = Math.round(Math.min(620, width * 9 / 16));
      renderer.setSize(width, height, true);
      camera.aspect = width / height;
      camera.updateProjectionMatrix();
      invalidate();
    }
    window.addEventListener('resize', resize);
    resize();
    function draw() {
      place(state.time);
      aim(state.time);
      renderer.render(scene, camera);
      if (labels.length) {
        var at = locate(main, state.time), projected = new THREE.Vector3();
        var rect = canvas.getBoundingClientRect();
        labels.forEach(function (label, i) {
          var pose = poseAt(main, at, i);
          projected.set(pose.x, pose.y, models[data.robots[i].model].top + 0.05).project(camera);
          label.hidden = !main.visible || projected.z > 1;
          label.style.left = ((projected.x + 1) / 2 * rect.width + 4) + 'px';
          label.style.top = ((1 - projected.y) / 2 * rect.height - 18) + 'px';
        });
      }
      ++frames;
      dirty = false;
    }
    var last = null;
    function tick(now) {
      if (state.playing && last !== null) {
        // A stalled frame (a busy machine, a hidden tab) continues the replay, not skips it.
        var time = state.time + Math.min(0.25, (now - last) / 1000) * state.speed;
        if (time >= end) { time = end; setPlaying(false); }
        seek(time);
      }
      last = now;
      if (dirty) draw();
      requestAnimationFrame(tick);
    }
    requestAnimationFrame(tick);
    return {invalidate: invalidate, cameraChanged: cameraChanged, setVisible: setVisible,
            draw: draw, frames: function () { return frames; },
            describe: function () {
              return runs.map(function (run) {
                var drawn = 0;
                run.group.traverse(function (o) { if (o.isInstancedMesh) drawn += o.count; });
                return {name: run.name, label: run.label, visible: run.group.visible,
                        instances: drawn, trailEvery: run.trailEvery,
                        robots: data.robots.map(function (robot, i) {
                          var model = models[robot.model];
                          var chassis = run.chassis[robot.model];
                          return {name: robot.name, model: model.name,
                                  vertices: chassis.mesh.geometry.attributes.position.count,
                                  color: '#' + chassis.colorOf(i).getHexString()};
                        })};
              });
            }};
  }

  // With no WebGL the clock still runs the slider, the label and the cursors.
  if (!view) {
    var last = null;
    (function tick(now) {
      if (state.playing && last !== null) {
        // A stalled frame (a busy machine, a hidden tab) continues the replay, not skips it.
        var time = state.time + Math.min(0.25, (now - last) / 1000) * state.speed;
        if (time >= end) { time = end; setPlaying(false); }
        seek(time);
      }
      last = now;
      requestAnimationFrame(tick);
    })(performance.now());
  }

  setCamera('top');
  seek(0);
  setPlaying(false);
  readFragment();

  window.formationReplay = {
    webgl: !!view,
    end: end,
    stride: data.stride,
    samples: main.t.length,
    time: function () { return state.time; },
    seek: function (time) { setPlaying(false); seek(time); },
    play: function (speed) { if (speed) setSpeed(speed); setPlaying(true); },
    pause: function () { setPlaying(false); },
    playing: function () { return state.playing; },
    camera: function () { return state.camera; },
    robot: function () { return data.robots[state.robot].name; },
    frames: function () { return view ? view.frames() : 0; },
    draw: function () { if (view) view.draw(); },
    describe: function () { return view ? view.describe() : []; },
    setVisible: function (name, visible) {
      runs.forEach(function (run, r) { if (run.name === name && view) view.setVisible(r, visible); });
    }
  };
})();
