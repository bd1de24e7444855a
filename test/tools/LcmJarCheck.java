// Prints "<class> <LCM_FINGERPRINT>" for every class named on the command line, loaded from the
// class path: what lcm-spy does to find the type of a message on a channel.
public class LcmJarCheck {
  public static void main(String[] args) throws Exception {
    for (String name : args) {
      Class<?> c = Class.forName(name);
      System.out.println(name + " " + c.getField("LCM_FINGERPRINT").getLong(null));
    }
  }
}
