/*
** kx_report_assets — the report page's own JavaScript and CSS
** (report/kx_report.js and report/kx_report.css), compiled into kneexo by
** report/embed.cmake so the page needs nothing beside the binary.
*/
#ifndef KX_REPORT_ASSETS_H
#define KX_REPORT_ASSETS_H

extern const char kx_report_js[];
extern const char kx_report_css[];

#endif
