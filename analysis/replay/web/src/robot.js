// The robot from its URDF text (urdf-loader). Per link, the <visual>
// geometry is drawn when it could be built, else the <collision> geometry
// (TRACER's robots ship collision primitives only). urdf-loader builds boxes,
// cylinders, spheres and meshes; <capsule> (pybullet's extension: length is
// the cylindrical part, along z) is added here. Meshes come from the page's
// mesh_files (base64) only: nothing is fetched.
import * as THREE from 'three';
import URDFLoader from 'urdf-loader';
import { STLLoader } from 'three/examples/jsm/loaders/STLLoader.js';
import { ColladaLoader } from 'three/examples/jsm/loaders/ColladaLoader.js';
import { OBJLoader } from 'three/examples/jsm/loaders/OBJLoader.js';

function decodeBase64(b64) {
  const s = atob(b64);
  const out = new Uint8Array(s.length);
  for (let i = 0; i < s.length; ++i) out[i] = s.charCodeAt(i);
  return out;
}

/** The mesh_files entry for a URDF filename: exact key, then without "package://", then a unique basename. */
export function findMesh(meshFiles, path) {
  if (Object.prototype.hasOwnProperty.call(meshFiles, path)) return meshFiles[path];
  const bare = path.replace(/^package:\/\//, '').replace(/^\.\//, '');
  for (const [k, v] of Object.entries(meshFiles)) {
    const kb = k.replace(/^package:\/\//, '').replace(/^\.\//, '');
    if (kb === bare) return v;
  }
  const base = bare.split('/').pop();
  const hits = Object.entries(meshFiles).filter(([k]) => k.split('/').pop() === base);
  return hits.length === 1 ? hits[0][1] : null;
}

function parseMesh(path, bytes, material) {
  const ext = (path.split('.').pop() || '').toLowerCase();
  if (ext === 'stl') {
    const geo = new STLLoader().parse(bytes.buffer);
    return new THREE.Mesh(geo, material || new THREE.MeshStandardMaterial());
  }
  const text = new TextDecoder().decode(bytes);
  if (ext === 'dae') return new ColladaLoader().parse(text, '').scene;
  if (ext === 'obj') {
    const obj = new OBJLoader().parse(text);
    if (material) obj.traverse((o) => { if (o.isMesh) o.material = material; });
    return obj;
  }
  throw new Error(`unsupported mesh format .${ext} (STL, DAE and OBJ are)`);
}

const PART_COLOURS = [
  [/foot|toe/i, '#2d3436'],
  [/calf|shin|lower/i, '#b2bec3'],
  [/thigh|upper/i, '#74828c'],
  [/hip|abad/i, '#4b5963'],
];
function partColour(linkName, isBase) {
  if (isBase) return '#2f6f9f';
  for (const [re, c] of PART_COLOURS) if (re.test(linkName)) return c;
  return '#8d99a3';
}

function geometryElement(urdfNode) {
  if (!urdfNode) return null;
  const g = [...urdfNode.children].find((n) => n.nodeName.toLowerCase() === 'geometry');
  return g && g.children[0] ? g.children[0] : null;
}

/**
 * Builds the robot. Returns { robot, joints (in joint_names order, null when
 * absent), missing_joints, meshes_loaded, meshes_missing, mesh_errors }.
 */
export function buildRobot(urdfText, meshFiles, jointNames) {
  const report = { meshes_loaded: [], meshes_missing: [], mesh_errors: [] };
  const loader = new URDFLoader();
  loader.parseVisual = true;
  loader.parseCollision = true;
  // package://pkg/rel resolves to itself: the key in mesh_files.
  loader.packages = (pkg) => 'package://' + pkg;
  loader.loadMeshCb = (path, manager, material, done) => {
    const b64 = findMesh(meshFiles, path);
    if (b64 == null) { report.meshes_missing.push(path); done(null); return; }
    try {
      done(parseMesh(path, decodeBase64(b64), material));
      report.meshes_loaded.push(path);
    } catch (e) {
      report.mesh_errors.push(`${path}: ${e.message}`);
      done(null);
    }
  };
  if (!urdfText.trim()) throw new Error('urdf_text is empty');
  const xml = new DOMParser().parseFromString(urdfText, 'text/xml');
  if (xml.getElementsByTagName('parsererror').length > 0 || !xml.querySelector('robot')) {
    throw new Error('urdf_text is not XML with a <robot> element');
  }
  const robot = loader.parse(xml);

  // Capsules, which urdf-loader leaves empty.
  const groups = [];
  robot.traverse((o) => { if (o.isURDFVisual || o.isURDFCollider) groups.push(o); });
  for (const g of groups) {
    const el = geometryElement(g.urdfNode);
    if (el && el.nodeName.toLowerCase() === 'capsule') {
      const r = parseFloat(el.getAttribute('radius')) || 0;
      const len = parseFloat(el.getAttribute('length')) || 0;
      const m = new THREE.Mesh(new THREE.CapsuleGeometry(r, len, 6, 16), new THREE.MeshStandardMaterial());
      m.rotation.x = Math.PI / 2;  // three's capsule runs along y, URDF's along z
      g.add(m);
    }
  }

  // Per link: visuals when any was built, else the collision shapes.
  const hasMesh = (o) => { let found = false; o.traverse((c) => { if (c.isMesh) found = true; }); return found; };
  const links = [];
  robot.traverse((o) => { if (o.isURDFLink) links.push(o); });
  for (const link of links) {
    const visuals = link.children.filter((c) => c.isURDFVisual);
    const colliders = link.children.filter((c) => c.isURDFCollider);
    const useVisual = visuals.some(hasMesh);
    for (const v of visuals) v.visible = useVisual;
    for (const c of colliders) {
      c.visible = !useVisual;
      const colour = partColour(link.urdfName || link.name, link === robot);
      c.traverse((m) => {
        if (m.isMesh) m.material = new THREE.MeshStandardMaterial({ color: colour, roughness: 0.55, metalness: 0.15 });
      });
    }
  }
  robot.traverse((m) => { if (m.isMesh) { m.castShadow = true; m.receiveShadow = false; } });

  const joints = jointNames.map((n) => robot.joints[n] ?? null);
  for (const j of joints) if (j) j.ignoreLimits = true;  // show what was simulated
  return {
    robot, joints,
    missing_joints: jointNames.filter((n, i) => !joints[i]),
    ...report,
  };
}

/** World-space box of the robot's visible meshes. */
export function visibleBox(robot) {
  const box = new THREE.Box3();
  robot.updateMatrixWorld(true);
  const visit = (o) => {
    if (!o.visible) return;
    if (o.isMesh) box.expandByObject(o, false);
    for (const c of o.children) visit(c);
  };
  visit(robot);
  return box;
}
