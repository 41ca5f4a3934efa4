// The viewer's ESLint config (its packages live in viewer/node_modules).
export { default } from "../../viewer/eslint.config.js";
