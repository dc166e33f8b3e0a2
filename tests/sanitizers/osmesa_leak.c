/* The smallest correct OSMesa program: create a context, make it current on a
 * buffer, clear, release, destroy. Under LeakSanitizer it still reports leaks
 * inside libOSMesa (Mesa 22.3, Debian 12): the reason for lsan.supp. */
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <stdlib.h>
int main(void){
  OSMesaContext c = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
  unsigned char *buf = malloc(64*64*4);
  if(!OSMesaMakeCurrent(c, buf, GL_UNSIGNED_BYTE, 64, 64)) return 1;
  glClearColor(1,0,0,1); glClear(GL_COLOR_BUFFER_BIT); glFinish();
  OSMesaMakeCurrent(NULL,NULL,0,0,0);
  OSMesaDestroyContext(c);
  free(buf);
  return 0;
}
