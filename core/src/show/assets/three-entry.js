export {
  Scene, PerspectiveCamera, WebGLRenderer, Mesh, Group, BufferGeometry, Float32BufferAttribute,
  MeshLambertMaterial, MeshBasicMaterial, LineBasicMaterial, LineDashedMaterial, LineSegments, Line,
  EdgesGeometry, GridHelper, AmbientLight, DirectionalLight, HemisphereLight, SphereGeometry,
  ArrowHelper, CylinderGeometry, Vector3, Quaternion, Color, DoubleSide, PlaneGeometry, AxesHelper, Box3, Sphere
} from 'three';
export { OrbitControls } from 'three/addons/controls/OrbitControls.js';
