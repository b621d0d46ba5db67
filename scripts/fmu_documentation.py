"""Writes an FMU's documentation/index.html from its modelDescription.xml (to stdout)."""
import html
import sys
import xml.etree.ElementTree as ET


def main(path):
    root = ET.parse(path).getroot()
    cs = root.find("CoSimulation")
    rows = []
    for v in root.find("ModelVariables"):
        kind = v[0]
        rows.append(
            "<tr>" + "".join(
                f"<td>{html.escape(str(x))}</td>"
                for x in (
                    v.get("valueReference"), v.get("name"), v.get("causality"),
                    v.get("variability"), kind.tag, kind.get("unit", kind.get("declaredType", "")),
                    kind.get("start", ""), v.get("description", ""),
                )
            ) + "</tr>"
        )
    flags = "".join(
        f"<li><code>{k}</code> = {html.escape(v)}</li>" for k, v in cs.attrib.items()
    )
    name = html.escape(root.get("modelName"))
    print(f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><title>{name}</title>
<style>body{{font-family:sans-serif;max-width:70em;margin:2em auto}}
table{{border-collapse:collapse}}td,th{{border:1px solid #ccc;padding:.2em .5em}}</style>
</head><body>
<h1>{name}</h1>
<p>{html.escape(root.get("description"))}</p>
<p>Electronic wedge brake after Che Hasan et al., "Simplifying the electronic wedge brake system
model through model order reduction techniques", Bulletin of Electrical Engineering and
Informatics 12(6), 2023. Version {html.escape(root.get("version"))},
GUID <code>{html.escape(root.get("guid"))}</code>.</p>
<p>Each step holds the input V_m over the communication step and advances the state by the
exact zero-order-hold solution of the linear model (no integration error, any step size).
All seven EWB FMUs share these names, value references and units, so one can replace another.</p>
<h2>Variables</h2>
<table><tr><th>vr</th><th>name</th><th>causality</th><th>variability</th><th>type</th>
<th>unit</th><th>start</th><th>description</th></tr>
{chr(10).join(rows)}
</table>
<h2>Co-Simulation capabilities</h2><ul>{flags}</ul>
</body></html>""")


if __name__ == "__main__":
    main(sys.argv[1])
