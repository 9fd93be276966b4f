export const CSS = `
* { box-sizing: border-box; }
html, body { margin: 0; height: 100%; background: #0f1115; color: #d8dce2; font: 13px system-ui, sans-serif; overflow: hidden; }
#app { display: grid; height: 100%; grid-template-columns: minmax(0, 1fr) 300px; grid-template-rows: 1fr auto 150px; grid-template-areas: "view side" "bar side" "plots side"; }
#view { grid-area: view; position: relative; min-height: 0; min-width: 0; }
#view canvas { display: block; width: 100%; height: 100%; }
#legend { position: absolute; left: 12px; bottom: 12px; background: rgba(15,17,21,0.8); padding: 6px 8px; border-radius: 4px; font-size: 11px; }
#legend canvas { display: block; width: 180px; height: 10px; margin: 3px 0; }
#legend .ticks { display: flex; justify-content: space-between; }
#title { position: absolute; left: 12px; top: 10px; font-size: 15px; font-weight: 600; text-shadow: 0 0 4px #000; }
#bar { grid-area: bar; display: flex; flex-wrap: wrap; gap: 6px; align-items: center; min-width: 0; padding: 6px 10px; background: #171a20; border-top: 1px solid #262a31; }
#bar button { background: #262b33; color: #d8dce2; border: 1px solid #363c46; border-radius: 3px; padding: 3px 8px; cursor: pointer; min-width: 30px; }
#bar button:hover { background: #303742; }
#slider { flex: 1 1 120px; min-width: 80px; }
#frameLabel { font-variant-numeric: tabular-nums; min-width: 250px; margin-left: auto; text-align: right; color: #aab0b8; }
#plots { grid-area: plots; display: grid; grid-template-columns: repeat(4, 1fr); gap: 4px; padding: 4px; background: #0f1115; min-width: 0; }
.plot { position: relative; min-width: 0; min-height: 0; }
.plot canvas { display: block; cursor: crosshair; }
#side { grid-area: side; min-width: 0; overflow-y: auto; overflow-x: hidden; padding: 10px 12px; background: #171a20; border-left: 1px solid #262a31; }
#side h2 { font-size: 12px; text-transform: uppercase; letter-spacing: 0.05em; color: #8b919a; margin: 14px 0 6px; }
#side h2:first-child { margin-top: 0; }
#side label { display: flex; align-items: center; gap: 6px; margin: 3px 0; overflow-wrap: anywhere; }
#side select { max-width: 100%; }
#side select, #side input[type=number] { background: #262b33; color: #d8dce2; border: 1px solid #363c46; border-radius: 3px; }
.swatch { display: inline-block; width: 10px; height: 10px; border-radius: 2px; }
table.summary { border-collapse: collapse; width: 100%; font-size: 12px; }
table.summary td { padding: 1px 2px; vertical-align: top; }
table.summary td:first-child { color: #8b919a; padding-right: 8px; white-space: nowrap; }
table.summary td:last-child { text-align: right; font-variant-numeric: tabular-nums; word-break: break-word; }
/* Narrow windows (down to 800 px) and laptop screens: a narrower side panel whose labels and
   run keys wrap instead of being cut, the frame label on a line of its own if the bar is full,
   and two plots a row. */
@media (max-width: 1100px) {
  #app { grid-template-columns: minmax(0, 1fr) 230px; }
  #side { padding: 8px; font-size: 12px; }
  #side select { width: 100%; font-size: 11px; }
  #frameLabel { min-width: 0; }
  table.summary td:first-child { white-space: normal; overflow-wrap: anywhere; padding-right: 4px; }
}
@media (max-width: 900px) {
  #plots { grid-template-columns: repeat(2, 1fr); }
  #app { grid-template-rows: 1fr auto 190px; }
}
@media (max-height: 700px) { #app { grid-template-rows: 1fr auto 130px; } }
@media (max-height: 700px) and (max-width: 900px) { #app { grid-template-rows: 1fr auto 170px; } }
.ok { color: #5cb85c; font-weight: 600; } .fail { color: #d9534f; font-weight: 600; }
body.figure #app { grid-template-columns: 1fr; grid-template-rows: 1fr; grid-template-areas: "view"; }
body.figure #bar, body.figure #plots, body.figure #side, body.figure #title { display: none; }
#error { position: absolute; inset: 0; padding: 24px; color: #ff8a80; white-space: pre-wrap; font-family: monospace; }
`;
